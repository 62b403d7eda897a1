#!/usr/bin/env python3
"""The calibrated clay on the paper's samples, at the paper's particle size, with packing seeds.

Runs each preset (`mudcrack run PRESET --set seed=S --set fidelity=F --set stop.end_w_pct=W`) and sets the
crack milestones beside the paper's (docs/parameters.md §1.2): the first soil–boundary and soil–soil
micro-crack (time, w), w at the first macro-crack and the blocks at the paper's snapshot water contents,
as the mean and standard deviation over the seeds. SR1 is the calibration's own sample (docs/calibration/
sr1-milestones.json); SC1, SR2 and SC2 are held out: never targets, so how they come out is the test.

  /usr/bin/python3 tests/benchmark/calibration_holdout.py --cases sr1,sc1 --seeds 1,2,3 --threads 2
  /usr/bin/python3 tests/benchmark/calibration_holdout.py --runs sc1:1,2,3 --runs sr2:1 --threads 1
Writes the table into docs/calibration.md (block "holdout") unless --no-write.
"""

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_runs as sr  # noqa: E402

# The paper's numbers (docs/parameters.md §1.2): sim = its simulation, exp = its experiment.
PAPER = {
    "sr1": {"sb_h": 3.7, "ss_h": 5.8, "macro_w": 124.2, "macro_w_exp": 127.1, "role": "calibrated on"},
    "sc1": {"sb_h": 3.4, "ss_h": 3.4, "macro_w": 126.8, "macro_w_exp": 122.7, "role": "held out"},
    "sr2": {"macro_w_exp": 133.0, "role": "held out"},
    "sc2": {"macro_w_exp": 122.0, "role": "held out"},
}


def first_break(summary, kind):
    fb = (summary.get("first_break") or {}).get(kind)
    return (fb["time_h"], fb["w_mean_pct"]) if fb else (None, None)


def mean_sd(values):
    v = np.array([x for x in values if x is not None], dtype=float)
    if len(v) == 0:
        return "–"
    missing = len(values) - len(v)
    text = f"{v.mean():.2f}" + (f" ± {v.std(ddof=1):.2f}" if len(v) > 1 else "")
    return text + (f" ({missing} of {len(values)} none)" if missing else "")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mudcrack")
    ap.add_argument("--cases", default="sr1,sc1,sr2,sc2")
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--runs", action="append", default=[],
                    help="CASE:SEEDS, e.g. sc1:1,2,3 (repeatable; instead of --cases and --seeds)")
    ap.add_argument("--tag", default="holdout", help="the block of docs/calibration.md to write")
    ap.add_argument("--fidelity", default="quick")
    ap.add_argument("--end-w", type=float, default=115.0, help="stop.end_w_pct of every run [%%]")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--set", action="append", default=[], help="an extra override for every run")
    ap.add_argument("--runs-dir", default=sr.scratch_dir("mudcrack-holdout"))
    ap.add_argument("--no-write", action="store_true")
    a = ap.parse_args()
    binary = sr.find_mudcrack(a.mudcrack)
    plan = [(r.split(":")[0], [int(x) for x in r.split(":")[1].split(",")]) for r in a.runs] or \
        [(case, [int(x) for x in a.seeds.split(",")]) for case in a.cases.split(",")]

    rows, commands = [], []
    for case, seeds in plan:
        runs = []
        for seed in seeds:
            sets = [f"seed={seed}", f"fidelity={a.fidelity}", f"stop.end_w_pct={a.end_w:g}"] + a.set
            out = os.path.join(a.runs_dir, f"{case}-{a.fidelity}-s{seed}")
            rec = sr.run_case(binary, case, out, sets, threads=a.threads)
            commands.append(sr.portable_command(sr.command_for(binary, case, out, sets, a.threads)) +
                            f"  # {rec.get('process_wall_s', 0):.0f} s")
            run = sr.load_run(out)
            if not sr.ok(run):
                sys.exit(f"error: {case} seed {seed} did not finish (see {out})")
            runs.append(run)
        p = PAPER.get(case, {})
        sb = [first_break(r["summary"], "soil_boundary") for r in runs]
        ss = [first_break(r["summary"], "soil_soil") for r in runs]
        macro = [(r["summary"].get("first_macro_crack") or {}).get("w_mean_pct") for r in runs]
        paper_macro = " / ".join(f"{p[k]:g}" for k in ("macro_w", "macro_w_exp") if k in p) or "–"
        rows.append([case, p.get("role", "–"), len(runs),
                     mean_sd([t for t, _ in sb]), f"{p['sb_h']:g}" if "sb_h" in p else "–",
                     mean_sd([t for t, _ in ss]), f"{p['ss_h']:g}" if "ss_h" in p else "–",
                     mean_sd(macro), paper_macro])
    header = ["sample", "role", "seeds", "first soil–boundary break [h]", "paper [h]",
              "first soil–soil break [h]", "paper [h]", "first macro-crack w [%]", "paper sim / exp [%]"]
    text = sr.md_table(header, rows) + "\n\nRuns (fidelity " + a.fidelity + f", stopped at w = {a.end_w:g} %; " \
        "a macro-crack after that counts as none):\n\n```\n" + "\n".join(commands) + "\n```"
    print(text)
    if not a.no_write:
        sr.replace_block(os.path.join(sr.REPO, "docs", "calibration.md"), a.tag, text)


if __name__ == "__main__":
    main()
