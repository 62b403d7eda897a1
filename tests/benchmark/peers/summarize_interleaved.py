"""Medians and ranges of a bench_interleaved.sh session: M particle-steps/s per peer and thread count.

Usage: python3 tests/benchmark/peers/summarize_interleaved.py RUNS_DIR
"""
import glob
import json
import os
import re
import statistics
import sys


def main(runs):
    rows = [json.loads(line) for line in open(os.path.join(runs, "side.jsonl")) if line.startswith("{")]
    bench_row = re.compile(r"\s+(elastic|damage)\s+threads \d+: ([0-9.e+]+) particle-steps/s.*load average "
                           r"([0-9.]+)–([0-9.]+)")
    print("| threads | mudcrack elastic | mudcrack damage | Yade CohFrict | LIGGGHTS (no bonds) | load average |")
    print("|---|---|---|---|---|---|")
    for th in (1, 2):
        yade = [r["result"]["particle_steps_per_s"] for r in rows
                if r["tag"].startswith(f"yade_60k_j{th}_") and r.get("result")]
        ligg = [r.get("particle_steps_per_s") or r["particles"] * r["steps"] / r["loop_s"] for r in rows
                if r["tag"].startswith(f"liggghts_60k_np{th}_") and r.get("loop_s")]
        loads = [r["load"] for r in rows if f"_j{th}_" in r["tag"] or f"_np{th}_" in r["tag"]]
        ours = {"elastic": [], "damage": []}
        for path in sorted(glob.glob(os.path.join(runs, f"bench-j{th}-r*.txt"))):
            for line in open(path):
                m = bench_row.match(line)
                if m:
                    ours[m.group(1)].append(float(m.group(2)))
                    loads += [float(m.group(3)), float(m.group(4))]

        def cell(v):
            if not v:
                return "–"
            return f"{statistics.median(v) / 1e6:.2f} [{min(v) / 1e6:.2f}–{max(v) / 1e6:.2f}]"
        print(f"| {th} | {cell(ours['elastic'])} | {cell(ours['damage'])} | {cell(yade)} | {cell(ligg)} | "
              f"{min(loads):.2f}–{max(loads):.2f} |")


if __name__ == "__main__":
    main(sys.argv[1])
