#!/usr/bin/python3
"""The paper complete, side by side, at its particle size: runs `sr1` and `sc1` as they ship (the paper's
particle size, the calibrated clay, each to the paper's last state: SR1 to w = 18.9 %, SC1 to 40 h,
w ≈ 15.1 %) on several packing seeds, and writes docs/paper-report.md: every statement the paper makes
that a number or a clear qualitative test can check, the paper's value, ours as the mean ± sd over the
seeds (each seed's value beside it), and a verdict (agrees / disagrees, with the size of the gap, by a
rule stated in the row). Figures (crack maps of seed 1 at the paper's snapshot water contents, micro-crack
and force-network histories) go to docs/figures/paper-report/.

Usage:
  /usr/bin/python3 tests/benchmark/paper_report.py --runs-dir RUNS_DIR              # run what is missing, write
  /usr/bin/python3 tests/benchmark/paper_report.py --runs-dir RUNS_DIR --report-only
  options: --seeds 1,2,3  --fidelity quick  --cases sr1,sc1  --jobs 2 (runs at once)  --threads 1 (per run)
Runs are reused when their command and the binary are the same (study_runs.run_case).
"""

import argparse
import concurrent.futures
import math
import os
import shutil
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_runs as sr  # noqa: E402
from paper_report_rows import CASE_TITLES, OURS_ONLY, ROWS  # noqa: E402


def run_dir(args, case, seed):
    return os.path.join(args.runs_dir, f"{case}-{args.fidelity}-s{seed}")


def run_sets(args, seed):
    return [f"seed={seed}", f"fidelity={args.fidelity}"] + args.set


def run_all(args, binary):
    """Runs every (case, seed) not yet there, `jobs` at once, the SR1 runs (the longest) first."""
    todo = [(c, s) for c in sorted(args.cases, key=lambda c: c != "sr1") for s in args.seeds]
    if args.report_only:
        return {k: sr.load_run(run_dir(args, *k)) for k in todo}

    def one(key):
        case, seed = key
        rec = sr.run_case(binary, case, run_dir(args, case, seed), run_sets(args, seed), args.threads,
                          args.timeout, args.rerun, log=lambda m: print(f"[{case} s{seed}] {m}", flush=True))
        return key, rec

    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for key, rec in pool.map(one, todo):
            if rec.get("rc") != 0:
                print(f"[{key[0]} s{key[1]}] failed: rc {rec.get('rc')}", file=sys.stderr)
    return {k: sr.load_run(run_dir(args, *k)) for k in todo}


CRACK_MAP_W = {"sr1": (124.2, 117.6, 100.7, 41.5, 18.9), "sc1": (126.8, 115.3, 71.6, 47)}


def values(measure, seed_runs):
    """The measure on each seed's run; nan for a run that has not finished (its files are partial)."""
    out = []
    for run in seed_runs:
        if not sr.ok(run):
            out.append(math.nan)
            continue
        try:
            v = float(measure(run))
        except (KeyError, TypeError, ValueError, IndexError):
            v = math.nan
        out.append(v)
    return out


def mean_sd(vals):
    v = [x for x in vals if not math.isnan(x) and not math.isinf(x)]
    if not v:
        return math.nan, math.nan
    return float(np.mean(v)), (float(np.std(v, ddof=1)) if len(v) > 1 else math.nan)


def fmt_stat(vals, nd):
    m, sd = mean_sd(vals)
    each = ", ".join(sr.fmt(x, nd) for x in vals)
    if math.isnan(m):
        return f"– ({each})"
    spread = f" ± {sr.fmt(sd, nd)}" if not math.isnan(sd) else ""
    return f"{sr.fmt(m, nd)}{spread} ({each})"


def case_rows(case, seed_runs):
    """The Markdown rows of one case, and (agrees, disagrees, no value) counted over the predictions."""
    lines, tally = [], {"agrees": 0, "disagrees": 0, "–": 0}
    for r in (r for r in ROWS if r["case"] == case):
        vals = values(r["measure"], seed_runs)
        verdict, gap = r["rule"](vals)
        if not r["fitted"]:
            tally[verdict] += 1
        mark = "**fitted**" if r["fitted"] else ("held out" if case != "sr1" else "prediction")
        lines.append([r["statement"], r["paper"], fmt_stat(vals, r["nd"]),
                      f"**{verdict}**" if verdict == "disagrees" else verdict, gap, mark, r["source"]])
    return lines, tally


def plot_case(case, seed_runs, seeds, figdir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = {}
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for k, (seed, run) in enumerate(zip(seeds, seed_runs)):
        ts = run["ts"]
        if not sr.ok(run) or "w_mean_pct" not in ts:
            continue  # an unfinished run's partial curve would read as a result
        c = f"C{k}"
        axes[0].plot(ts["w_mean_pct"], ts["microcracks_soil_boundary"], c, lw=1, label=f"soil–boundary, seed {seed}")
        axes[0].plot(ts["w_mean_pct"], ts["microcracks_soil_soil"], c, lw=1, ls="--", label=f"soil–soil, seed {seed}")
        axes[1].plot(ts["w_mean_pct"], ts["compression_fraction"], c, lw=1.2, label=f"all, seed {seed}")
        axes[1].plot(ts["w_mean_pct"], ts["lip_compression_fraction"], c, lw=0.8, ls="--", label=f"near lips, seed {seed}")
        axes[1].plot(ts["w_mean_pct"], ts["interior_compression_fraction"], c, lw=0.8, ls=":",
                     label=f"interiors, seed {seed}")
    if case == "sr1":
        axes[0].plot([100.7, 100.7], [11883, 2896], "k^", ms=8, label="paper at 20 h (its 66 468 soil particles)")
    for ax in axes:
        ax.invert_xaxis()
        ax.set_xlabel("mean w (%)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6)
    axes[0].set_yscale("symlog", linthresh=10)
    axes[0].set_ylim(bottom=0)
    axes[0].set_ylabel("micro-cracks (broken bonds)")
    axes[1].set_ylabel("fraction of intact soil–soil bonds in compression")
    fig.suptitle(CASE_TITLES[case], fontsize=9)
    fig.tight_layout()
    names["history"] = f"{case}_history.png"
    fig.savefig(os.path.join(figdir, names["history"]), dpi=100)
    plt.close(fig)
    return names


def copy_crack_maps(case, run, seed, figdir):
    """Seed `seed`'s crack maps at the paper's water contents, copied beside the report."""
    out = []
    for w in CRACK_MAP_W[case]:
        src = os.path.join(run["dir"], f"crack_map_w{w:g}.png")
        if os.path.exists(src):
            name = f"{case}_s{seed}_crack_map_w{w:g}.png"
            shutil.copyfile(src, os.path.join(figdir, name))
            out.append((w, name))
    return out


def case_section(args, case, seed_runs, figdir):
    """The report's section of one case: how it was run, the rows, ours-only figures, plots and maps."""
    wall, loads, heads = 0.0, [], set()
    for r in seed_runs:
        rec = r.get("record") or {}
        wall += float(rec.get("process_wall_s", 0.0))
        if rec.get("loadavg_before"):
            loads.append(rec["loadavg_before"][0])
        if rec.get("git_head"):
            heads.add(rec["git_head"])
    done = [s for s, r in zip(args.seeds, seed_runs) if sr.ok(r)]
    lines, tally = case_rows(case, seed_runs)
    cmd = (f"/usr/bin/python3 tests/benchmark/paper_report.py --runs-dir RUNS_DIR --cases {case}"
           f" --seeds {','.join(map(str, args.seeds))} --fidelity {args.fidelity}"
           + "".join(f" --set {s}" for s in args.set))
    walls = ", ".join(sr.fmt(sr.sim_wall(r), 0) for r in seed_runs)
    ends = ", ".join(sr.fmt(((r["summary"] or {}).get("final") or {}).get("w_mean_pct", math.nan), 1)
                     for r in seed_runs)
    parts = [f"## {CASE_TITLES[case]}\n",
             f"Produced by `{cmd}` (each run: `mudcrack run {case} --out RUNS_DIR/{case}-{args.fidelity}-sS --threads "
             f"{args.threads} --set seed=S --set fidelity={args.fidelity}`), repository at {', '.join(sorted(heads)) or '?'} when the runs started. "
             f"Seeds {', '.join(map(str, args.seeds))} (finished: {', '.join(map(str, done)) or 'none'}); final mean w "
             f"{ends} %; wall time {walls} s ({wall / 3600:.2f} h in all, {args.jobs} runs at once, load average "
             f"{min(loads) if loads else math.nan:.1f}–{max(loads) if loads else math.nan:.1f} at their starts on a "
             f"{os.cpu_count()}-core box shared with builds).\n",
             f"Predictions (rows not fitted): {tally['agrees']} agree, {tally['disagrees']} disagree, "
             f"{tally['–']} without a value.\n",
             sr.md_table(["the paper says", "paper", "mudcrack: mean ± sd (each seed)", "verdict", "gap (rule)", "",
                          "paper source"], lines)]
    extra = [[label, fmt_stat(values(m, seed_runs), 2)] for c, label, m in OURS_ONLY if c == case]
    if extra:
        parts += ["\nOurs, where the paper gives no number:\n",
                  sr.md_table(["observable", "mudcrack: mean ± sd (each seed)"], extra)]
    figs = plot_case(case, seed_runs, args.seeds, figdir)
    parts.append(f"\n![{case}: micro-cracks and compressive fractions against w](figures/paper-report/{figs['history']})\n")
    maps = copy_crack_maps(case, seed_runs[0], args.seeds[0], figdir)
    if maps:
        parts.append(f"Crack maps of seed {args.seeds[0]} at the paper's water contents: " + " · ".join(
            f"[w = {w:g} %](figures/paper-report/{n})" for w, n in maps) + "\n")
    return "\n".join(parts)


def write_report(args, runs):
    """Writes each case's section into its own block of docs/paper-report.md (other blocks are kept)."""
    figdir = os.path.join(args.docs_dir, "figures", "paper-report")
    os.makedirs(figdir, exist_ok=True)
    path = os.path.join(args.docs_dir, "paper-report.md")
    if not os.path.exists(path):
        with open(path, "w") as f:
            f.write("# The paper side by side, at its particle size\n\n"
                    "<!-- Written by tests/benchmark/paper_report.py; the discussion block is kept on rewrite. -->\n\n"
                    "<!-- discussion:begin -->\n<!-- discussion:end -->\n")
    for case in args.cases:
        sr.replace_block(path, f"paper-report-{case}",
                         case_section(args, case, [runs[(case, s)] for s in args.seeds], figdir))
    print(f"wrote {path}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mudcrack", help="mudcrack binary (default $MUDCRACK_BIN or build/bin/mudcrack)")
    ap.add_argument("--cases", type=lambda s: s.split(","), default=["sr1", "sc1"])
    ap.add_argument("--seeds", type=lambda s: [int(x) for x in s.split(",")], default=[1, 2, 3])
    ap.add_argument("--fidelity", default="quick")
    ap.add_argument("--set", action="append", default=[], help="extra field=value for every run")
    ap.add_argument("--threads", type=int, default=1, help="threads per run")
    ap.add_argument("--jobs", type=int, default=2, help="runs at once")
    ap.add_argument("--runs-dir", default=sr.scratch_dir("mudcrack-paper-report"))
    ap.add_argument("--docs-dir", default=os.path.join(sr.REPO, "docs"))
    ap.add_argument("--timeout", type=float)
    ap.add_argument("--rerun", action="store_true")
    ap.add_argument("--report-only", action="store_true", help="no runs: write the report from the runs there")
    args = ap.parse_args()
    binary = sr.find_mudcrack(args.mudcrack)
    runs = run_all(args, binary)
    missing = [k for k, r in runs.items() if not sr.ok(r)]
    if missing:
        print("not finished: " + ", ".join(f"{c} s{s}" for c, s in missing), file=sys.stderr)
    write_report(args, runs)
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
