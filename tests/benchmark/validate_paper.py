#!/usr/bin/python3
"""The paper side by side: runs the `sr1` and `sc1` presets with both readings of the van Genuchten α unit
(the default 1/m and `--set hydraulics.alpha_unit=1/kPa`) through `mudcrack run`, then writes
docs/validation.md with plots in docs/figures/ and the numbers in docs/data/validation_summary.csv.

Each measured quantity stands beside the paper's number (Tran, Bui & Nguyen; the numbers are collected in
docs/parameters.md §1.2 and §2): w(t) at the paper's (time, w) points, the first
soil–boundary and soil–soil micro-crack, w at the first macro-crack, the number of macro-cracks, micro-crack
counts by type at 20 h, top/bottom water contents, the delivered evaporation against the prescribed E(t),
and the crack maps.

Usage:
  /usr/bin/python3 tests/benchmark/validate_paper.py                       # resolution 0.5, both units
  /usr/bin/python3 tests/benchmark/validate_paper.py --resolution 1.0      # the paper's particle size
  /usr/bin/python3 tests/benchmark/validate_paper.py --to-paper-end        # each case to the paper's last state
  /usr/bin/python3 tests/benchmark/validate_paper.py --report-only         # rewrite the report from the runs
Runs are kept in --runs-dir (default: mudcrack-validation in the system's temporary directory) and reused when their command is the same.
"""

import argparse
import csv
import math
import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_runs as sr  # noqa: E402

UNITS = [("1/m", "alpha-1m"), ("1/kPa", "alpha-1kPa")]

# The paper's numbers (docs/parameters.md §1.2 and §2). "sim" = the paper's simulation, "exp" = its experiment.
PAPER = {
    "sr1": {
        "title": "SR1: rectangular mould 251 × 25 × 12.4 mm, w0 = 159.6 %",
        "soil_particles": 66468,
        "boundary_particles": 27595,
        "wt": [(0.0, 159.6), (3.7, 149.4), (5.8, 143.6), (20.0, 100.7), (46.1, 41.5)],
        "wt_note": "paper simulation (which it says matches the experiment, Fig. 13)",
        "first_sb": (3.7, 149.4),
        "first_ss": (5.8, 143.6),
        "fmc_sim": 124.2,
        "fmc_exp": 127.1,
        "first_crack_exp_typical": 133.0,
        "macro_count_w": 117.6,
        "macro_count_sim": 3,
        "macro_count_exp_final": 5,
        "stable_w_exp": 92.0,
        "mc_20h": {"soil-boundary": 11883, "soil-soil": 2896},
        "topbot_w": 96.5,
        "final_w": 18.9,
        "crack_maps": [124.2, 117.6, 100.7, 41.5],
    },
    "sc1": {
        "title": "SC1: circular mould Ø140 × 5 mm, w0 = 156.7 %",
        "soil_particles": 64751,
        "boundary_particles": 38298,
        "wt": [(0.0, 156.7), (3.4, 135.0), (20.0, 47.0)],
        "wt_note": "paper simulation (Fig. 24a); the 3.4 h value is 'about 135 %'",
        "first_any": (3.4, 135.0),
        "fmc_sim": 126.8,
        "fmc_exp": 122.7,
        "first_crack_exp_typical": 122.0,
        "stable_w_exp": 80.0,
        "ss_dominates_until_h": 6.3,
        "few_after": (20.0, 47.0),
        "topbot_w": 71.6,
        "final_w": 15.1,
        "crack_maps": [126.8, 115.3, 71.6, 47.0],
    },
}


def blocks_at_w(run, w):
    """Soil blocks at the first sample whose mean w is at or below w; nan if never reached."""
    ts = run["ts"]
    if "w_mean_pct" not in ts:
        return math.nan
    idx = [k for k, v in enumerate(ts["w_mean_pct"]) if v <= w]
    return float(ts["blocks"][idx[0]]) if idx else math.nan


def last_rise_w(run):
    s = run["summary"] or {}
    rises = s.get("blocks", {}).get("rises", [])
    return float(rises[-1]["w_mean_pct"]) if rises else math.nan


def delivered_rate(run):
    """(t_mid [h], delivered g/h, prescribed g/h): rates between samples from evaporated_g and
    evaporated_g + shortfall_g."""
    ts = run["ts"]
    if len(ts.get("time_h", [])) < 2:
        return [], [], []
    t, ev, sh = ts["time_h"], ts["evaporated_g"], ts["shortfall_g"]
    tm, dl, pr = [], [], []
    for k in range(1, len(t)):
        dt = t[k] - t[k - 1]
        if dt <= 0:
            continue
        tm.append(0.5 * (t[k] + t[k - 1]))
        dl.append((ev[k] - ev[k - 1]) / dt)
        pr.append((ev[k] + sh[k] - ev[k - 1] - sh[k - 1]) / dt)
    return tm, dl, pr


def run_all(args, binary):
    runs = {}
    for case in args.cases:
        for unit, key in UNITS:
            if unit not in args.units:
                continue
            sets = [f"resolution={args.resolution}", f"hydraulics.alpha_unit={unit}"]
            end_h = args.end_time_h
            if not end_h and args.to_paper_end:
                end_h = float(math.ceil(PAPER[case]["wt"][-1][0]))
            if end_h:
                sets.append(f"stop.end_time_h={end_h}")
            if args.max_wall_s:
                sets.append(f"stop.max_wall_s={args.max_wall_s}")
            sets += args.set
            out = os.path.join(args.runs_dir, f"{case}_{key}_res{args.resolution:g}")
            print(f"[{case} α in {unit}]")
            if args.report_only:
                rec = sr.load_run(out)["record"]
            else:
                rec = sr.run_case(binary, case, out, sets, args.threads, args.timeout, args.rerun)
            run = sr.load_run(out)
            run["record"] = rec
            run["sets"] = sets
            runs[(case, unit)] = run
    return runs


def plot_case(args, case, runs, figdir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    P = PAPER[case]
    colors = {"1/m": "tab:blue", "1/kPa": "tab:red"}
    figs = {}
    # w(t), top and bottom
    fig, ax = plt.subplots(figsize=(8, 5))
    for unit, _ in UNITS:
        run = runs.get((case, unit))
        if not run or len(run["ts"].get("time_h", [])) == 0:
            continue
        ts = run["ts"]
        ax.plot(ts["time_h"], ts["w_mean_pct"], color=colors[unit], lw=2, label=f"mean w, α in {unit}")
        ax.plot(ts["time_h"], ts["w_top_pct"], color=colors[unit], lw=0.8, ls="--", label=f"top half, {unit}")
        ax.plot(ts["time_h"], ts["w_bottom_pct"], color=colors[unit], lw=0.8, ls=":", label=f"bottom half, {unit}")
        fm = (run["summary"] or {}).get("first_macro_crack")
        if fm:
            ax.plot([fm["time_h"]], [fm["w_mean_pct"]], marker="v", color=colors[unit], ms=9, ls="",
                    label=f"first macro-crack, {unit}")
    t, w = zip(*P["wt"])
    ax.plot(t, w, "ko", ms=7, label="paper (t, w)")
    ax.axhline(P["fmc_sim"], color="k", lw=0.6, ls="-.")
    ax.annotate(f"paper: first macro-crack {P['fmc_sim']} %", (0.5, P["fmc_sim"] + 1), fontsize=7)
    ax.set_xlabel("time (h)")
    ax.set_ylabel("gravimetric water content w (%)")
    ax.set_title(P["title"], fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    figs["wt"] = f"validation_{case}_wt.png"
    fig.savefig(os.path.join(figdir, figs["wt"]), dpi=110)
    plt.close(fig)

    # micro-cracks by type against time and against w
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for unit, _ in UNITS:
        run = runs.get((case, unit))
        if not run or len(run["ts"].get("time_h", [])) == 0:
            continue
        ts = run["ts"]
        for col, ls, lab in (("microcracks_soil_boundary", "-", "soil–boundary"), ("microcracks_soil_soil", "--", "soil–soil")):
            axes[0].plot(ts["time_h"], ts[col], color=colors[unit], ls=ls, label=f"{lab}, {unit}")
            axes[1].plot(ts["w_mean_pct"], ts[col], color=colors[unit], ls=ls, label=f"{lab}, {unit}")
    if "mc_20h" in P:
        axes[0].plot([20, 20], [P["mc_20h"]["soil-boundary"], P["mc_20h"]["soil-soil"]], "k^", ms=8,
                     label="paper at 20 h (its 66 468 soil particles)")
    axes[1].invert_xaxis()
    axes[0].set_xlabel("time (h)")
    axes[1].set_xlabel("mean w (%)")
    for ax in axes:
        ax.set_ylabel("micro-cracks (broken bonds)")
        ax.set_yscale("symlog", linthresh=10)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle(P["title"] + f" — micro-cracks (resolution {args.resolution:g})", fontsize=10)
    fig.tight_layout()
    figs["mc"] = f"validation_{case}_microcracks.png"
    fig.savefig(os.path.join(figdir, figs["mc"]), dpi=110)
    plt.close(fig)

    # evaporation delivered against prescribed
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for unit, _ in UNITS:
        run = runs.get((case, unit))
        if not run:
            continue
        tm, dl, pr = delivered_rate(run)
        if not tm:
            continue
        ax.plot(tm, pr, color="k", lw=1, label="prescribed E(t)·A_ss0" if unit == "1/m" else None)
        ax.plot(tm, dl, color=colors[unit], lw=1.5, label=f"delivered, α in {unit}")
    ax.set_xlabel("time (h)")
    ax.set_ylabel("evaporation rate (g/h)")
    ax.set_title(P["title"] + " — evaporation", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    figs["evap"] = f"validation_{case}_evaporation.png"
    fig.savefig(os.path.join(figdir, figs["evap"]), dpi=110)
    plt.close(fig)
    return figs


def copy_crack_maps(case, runs, figdir):
    """Copies each run's crack-map PNGs to docs/figures; returns {unit: [(label, file)]}."""
    out = {}
    for unit, key in UNITS:
        run = runs.get((case, unit))
        if not run or not run["summary"]:
            continue
        maps = run["summary"].get("outputs", {}).get("crack_maps", [])
        lst = []
        for mp in maps:
            src = os.path.join(run["dir"], mp["name"])
            if not os.path.exists(src):
                continue
            dst = f"validation_{case}_{key}_{mp['name']}"
            shutil.copyfile(src, os.path.join(figdir, dst))
            tgt = mp.get("target_w_pct")
            label = (f"target {tgt:g} %: " if isinstance(tgt, (int, float)) else "final: ") + \
                    f"w = {mp['w_mean_pct']:.1f} % at {mp['time_h']:.2f} h"
            lst.append((label, dst))
        out[unit] = lst
    return out


def case_rows(case, runs, res):
    """Rows (quantity, paper sim, paper exp, ours 1/m, ours 1/kPa, note) for one case."""
    P = PAPER[case]
    f = sr.fmt
    R = {u: runs.get((case, u)) for u, _ in UNITS}

    def each(fn):
        vals = []
        for u, _ in UNITS:
            r = R[u]
            vals.append(fn(r) if r and r["summary"] else "not run")
        return vals

    rows = []
    for t, w in P["wt"][1:]:
        rows.append([f"w at {t:g} h (%)", f(w, 1), "–"] + each(lambda r, t=t: f(sr.at_t(r, "w_mean_pct", t), 1)) +
                    ["mean w of the soil"])
    rows.append([f"final w (%), time (h)", f(P["final_w"], 1), "–"] +
                each(lambda r: f"{f(r['summary']['final']['w_mean_pct'], 1)} at {f(r['summary']['final']['time_h'], 1)} h") +
                ["rect: 'late-stage' value; circ: final"])
    if "first_sb" in P:
        for key, lab in (("first_sb", "soil-boundary"), ("first_ss", "soil-soil")):
            t, w = P[key]
            rows.append([f"first {lab} micro-crack: time (h) / w (%)", f"{t:g} / {w:g}", "–"] +
                        each(lambda r, lab=lab: "{} / {}".format(*[f(x, 1 if k else 2) for k, x in enumerate(sr.first_event(r, lab))])) +
                        [""])
    else:
        t, w = P["first_any"]
        for lab in ("soil-boundary", "soil-soil"):
            rows.append([f"first {lab} micro-crack: time (h) / w (%)", f"≈{t:g} / ≈{w:g}", "–"] +
                        each(lambda r, lab=lab: "{} / {}".format(*[f(x, 1 if k else 2) for k, x in enumerate(sr.first_event(r, lab))])) +
                        ["paper: both types from ≈3.4 h"])
        h = P["ss_dominates_until_h"]
        rows.append([f"soil–soil > soil–boundary until (h)", f"{h:g}", "–"] +
                    each(lambda r: f(_ss_dominates_until(r), 2)) + ["last sample with more ss than sb micro-cracks"])
    rows.append(["w at first macro-crack (%)", f(P["fmc_sim"], 1), f"{P['fmc_exp']:g} ({'SR1' if case == 'sr1' else 'SC1'}); "
                 f"≈{P['first_crack_exp_typical']:g} typical"] +
                each(lambda r: f(sr.first_macro_w(r), 1) + (f" at {f(r['summary']['first_macro_crack']['time_h'], 2)} h"
                                                            if r["summary"].get("first_macro_crack") else " (none)")) +
                ["first rise of the soil-block count"])
    if "macro_count_w" in P:
        w = P["macro_count_w"]
        rows.append([f"macro-cracks at w = {w:g} % (blocks − 1)", f"{P['macro_count_sim']}", "3 (2 more later: 5)"] +
                     each(lambda r, w=w: f(blocks_at_w(r, w) - 1, 0)) + ["a strip: each transverse crack adds a block"])
    rows.append(["final soil blocks", "–", "–"] + each(lambda r: f(sr.final_blocks(r), 0)) + ["blocks of ≥ 1 % of the soil"])
    rows.append(["w of the last new block (%)", "–", f"crack count stable by ≈{P['stable_w_exp']:g}"] +
                each(lambda r: f(last_rise_w(r), 1)) + [""])
    if "mc_20h" in P:
        for lab in ("soil-boundary", "soil-soil"):
            n_p = P["mc_20h"][lab]
            rows.append([f"{lab} micro-cracks at 20 h (raw; × {P['soil_particles']}/our soil particles)", f"{n_p}", "–"] +
                        each(lambda r, lab=lab: _count_pair(r, lab, P)) + ["scaling by particle count is a rough guide"])
        rows.append(["soil–boundary / soil–soil at 20 h", f(P["mc_20h"]["soil-boundary"] / P["mc_20h"]["soil-soil"], 2), "–"] +
                    each(lambda r: f(_ratio(sr.events_until(r, "soil-boundary", t_h=20.0), sr.events_until(r, "soil-soil", t_h=20.0)), 2)) +
                    [""])
    else:
        t, w = P["few_after"]
        rows.append([f"share of micro-cracks after {t:g} h", "'only a few'", "–"] +
                    each(lambda r: f(_share_after(r, t), 3)) + [""])
    wtb = P["topbot_w"]
    rows.append([f"top / bottom half w at mean {wtb:g} % (%)", "top drier than bottom (Fig. "
                 f"{'19' if case == 'sr1' else '24b'}; no numbers)", "top drier (Nahlawi & Kodikara 2006)"] +
                each(lambda r: f"{f(sr.at_w(r, 'w_top_pct', wtb), 1)} / {f(sr.at_w(r, 'w_bottom_pct', wtb), 1)}") + [""])
    rows.append(["evaporation delivered / prescribed (g), shortfall %", "prescribed E(t) (fitted to the paper's w(t))", "–"] +
                each(_evap_text) + ["whole run"])
    rows.append(["evaporation shortfall by 20 h (g)", "–", "–"] +
                each(lambda r: f(sr.at_t(r, "shortfall_g", 20.0), 2)) + [""])
    rows.append(["particles soil + boundary", f"{P['soil_particles']} + {P['boundary_particles']}", "–"] +
                each(lambda r: f"{r['summary']['particles']['soil']} + {r['summary']['particles']['boundary']}") +
                [f"resolution {res:g}"])
    rows.append(["run: status, wall time (s)", "–", "–"] +
                each(lambda r: f"{r['summary']['status']['code']}, {f(sr.sim_wall(r), 0)}") + [""])
    return rows


def _ss_dominates_until(r):
    ts = r["ts"]
    last = math.nan
    for k in range(len(ts.get("time_h", []))):
        if ts["microcracks_soil_soil"][k] > ts["microcracks_soil_boundary"][k]:
            last = ts["time_h"][k]
    return last


def _count_pair(r, lab, P):
    n = sr.events_until(r, lab, t_h=20.0)
    if (r["summary"]["final"]["time_h"] < 20.0 - 1e-9):
        return f"not reached (run ended at {r['summary']['final']['time_h']:.1f} h)"
    scale = P["soil_particles"] / r["summary"]["particles"]["soil"]
    return f"{n}; ×{scale:.1f} = {n * scale:.0f}"


def _ratio(a, b):
    return a / b if b else math.nan


def _share_after(r, t):
    n_all = len(r["ev"].get("time_h", []))
    if n_all == 0 or r["summary"]["final"]["time_h"] < t:
        return math.nan
    return float((r["ev"]["time_h"] > t).sum()) / n_all


def _evap_text(r):
    w = r["summary"]["water"]
    pres = w["prescribed_g"]
    return f"{w['evaporated_g']:.2f} / {pres:.2f}, {100.0 * w['evaporation_shortfall_g'] / pres if pres else math.nan:.1f} %"


def stage_rows(runs):
    stages = []
    for r in runs.values():
        for k in sr.stage_seconds_per_hour(r):
            if k not in stages:
                stages.append(k)
    rows = []
    for (case, unit), r in runs.items():
        per = sr.stage_seconds_per_hour(r)
        if not per:
            continue
        tot = sum(per.values())
        rows.append([f"{case}, α in {unit}", sr.fmt(r["summary"]["final"]["time_h"], 1), sr.fmt(sr.sim_wall(r), 0)] +
                    [sr.fmt(per.get(s), 2) for s in stages] + [sr.fmt(tot, 2)])
    return stages, rows


def write_csv(path, runs):
    cols = ["case", "alpha_unit", "resolution", "status", "soil_particles", "boundary_particles", "sim_wall_s",
            "final_time_h", "final_w_pct", "w_first_macro_pct", "t_first_macro_h", "final_blocks",
            "first_sb_time_h", "first_sb_w_pct", "first_ss_time_h", "first_ss_w_pct", "mc_sb_20h", "mc_ss_20h",
            "w_3.4h", "w_3.7h", "w_5.8h", "w_20h", "w_46.1h", "evaporated_g", "prescribed_g", "shortfall_g", "command"]
    with open(path, "w", newline="") as fh:
        wr = csv.writer(fh)
        wr.writerow(cols)
        for (case, unit), r in runs.items():
            s = r["summary"]
            if not s:
                continue
            fm = s.get("first_macro_crack") or {}
            sb, ss = sr.first_event(r, "soil-boundary"), sr.first_event(r, "soil-soil")
            vals = [case, unit, r["sets"][0].split("=")[1], s["status"]["code"], s["particles"]["soil"],
                    s["particles"]["boundary"], sr.sim_wall(r), s["final"]["time_h"], s["final"]["w_mean_pct"],
                    fm.get("w_mean_pct", ""), fm.get("time_h", ""), s["blocks"]["final"], sb[0], sb[1], ss[0], ss[1],
                    sr.events_until(r, "soil-boundary", t_h=20.0) if s["final"]["time_h"] >= 20 else "",
                    sr.events_until(r, "soil-soil", t_h=20.0) if s["final"]["time_h"] >= 20 else "",
                    sr.at_t(r, "w_mean_pct", 3.4), sr.at_t(r, "w_mean_pct", 3.7), sr.at_t(r, "w_mean_pct", 5.8),
                    sr.at_t(r, "w_mean_pct", 20.0), sr.at_t(r, "w_mean_pct", 46.1), s["water"]["evaporated_g"],
                    s["water"]["prescribed_g"], s["water"]["evaporation_shortfall_g"], (r["record"] or {}).get("command", "")]
            wr.writerow([f"{v:.6g}" if isinstance(v, float) else v for v in vals])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mudcrack", help="mudcrack binary (default $MUDCRACK_BIN or build/bin/mudcrack)")
    ap.add_argument("--resolution", type=float, default=0.5, help="case resolution (1: the paper's particle size; "
                    "default 0.5: twice the paper's radii, about 1/8 of its particles)")
    ap.add_argument("--cases", type=lambda s: s.split(","), default=["sr1", "sc1"])
    ap.add_argument("--units", type=lambda s: s.split(","), default=["1/m", "1/kPa"], help="α unit readings")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--end-time-h", type=float, help="stop.end_time_h for every run (default: the preset's)")
    ap.add_argument("--to-paper-end", action="store_true",
                    help="stop each case at the first whole hour at or past the paper's last w(t) point "
                    "(sr1 47 h, sc1 20 h) instead of the preset's end time; --end-time-h wins")
    ap.add_argument("--max-wall-s", type=float, help="stop.max_wall_s for every run (a run that hits it ends "
                    "cleanly with its outputs; the report says where it stopped)")
    ap.add_argument("--set", action="append", default=[], help="extra field=value for every run")
    ap.add_argument("--runs-dir", default=sr.scratch_dir("mudcrack-validation"))
    ap.add_argument("--docs-dir", default=os.path.join(sr.REPO, "docs"))
    ap.add_argument("--timeout", type=float)
    ap.add_argument("--rerun", action="store_true")
    ap.add_argument("--report-only", action="store_true", help="no runs: rewrite the report from the runs there")
    args = ap.parse_args()
    binary = sr.find_mudcrack(args.mudcrack)
    runs = run_all(args, binary)

    figdir = os.path.join(args.docs_dir, "figures")
    datadir = os.path.join(args.docs_dir, "data")
    os.makedirs(figdir, exist_ok=True)
    os.makedirs(datadir, exist_ok=True)
    write_csv(os.path.join(datadir, "validation_summary.csv"), runs)

    L = []
    cmdline = "/usr/bin/python3 tests/benchmark/validate_paper.py " + " ".join(sys.argv[1:])
    L.append("# Validation: the paper side by side")
    L.append("")
    L.append("<!-- Written by tests/benchmark/validate_paper.py; the discussion block below is kept on rewrite. -->")
    L.append("")
    L.append(f"Produced by `{cmdline.strip()}` (runs with `mudcrack run PRESET --set resolution={args.resolution:g} "
             "--set hydraulics.alpha_unit=UNIT ...`; the commands are listed at the end). "
             f"Resolution {args.resolution:g}: particle radii are the paper's ÷ {args.resolution:g}"
             + (" — **coarser than the paper**, which used radii 0.45–0.70 mm" if args.resolution < 1 else "")
             + ". Paper numbers: Tran, Bui & Nguyen, as collected in `docs/parameters.md` "
             "§1.2 and §2 ('sim' = the paper's simulation, 'exp' = its experiment). Micro-crack counts scale with "
             "the number of bonds, so at another resolution only their ratios and timing compare directly.")
    L.append("")
    old = open(os.path.join(args.docs_dir, "validation.md")).read() if os.path.exists(os.path.join(args.docs_dir, "validation.md")) else ""
    disc = ""
    if "<!-- discussion:begin -->" in old and "<!-- discussion:end -->" in old:
        disc = old[old.index("<!-- discussion:begin -->"): old.index("<!-- discussion:end -->") + len("<!-- discussion:end -->")]
    L.append(disc or "<!-- discussion:begin -->\n(no discussion yet)\n<!-- discussion:end -->")
    L.append("")
    for case in args.cases:
        P = PAPER[case]
        L.append(f"## {P['title']}")
        L.append("")
        figs = plot_case(args, case, runs, figdir)
        L.append(sr.md_table(["quantity", "paper (sim)", "paper (exp)", "ours, α in 1/m", "ours, α in 1/kPa", "note"],
                             case_rows(case, runs, args.resolution)))
        L.append("")
        L.append(f"![w(t) {case}](figures/{figs['wt']})")
        L.append("")
        L.append(f"![micro-cracks {case}](figures/{figs['mc']})")
        L.append("")
        L.append(f"![evaporation {case}](figures/{figs['evap']})")
        L.append("")
        maps = copy_crack_maps(case, runs, figdir)
        for unit, lst in maps.items():
            if not lst:
                continue
            L.append(f"Crack maps, α in {unit} (paper maps at w = {', '.join(f'{x:g}' for x in P['crack_maps'])} %):")
            L.append("")
            L.append(sr.md_table([lab for lab, _ in lst], [[f"![]({'figures/' + fn})" for _, fn in lst]]))
            L.append("")
    stages, rows = stage_rows(runs)
    if rows:
        L.append("## Time per physical hour, per engine stage")
        L.append("")
        L.append("Wall seconds per physical hour of drying (summary.json `stage_seconds` ÷ final time), "
                 f"{args.threads} threads, on this machine (load from other users not controlled):")
        L.append("")
        L.append(sr.md_table(["run", "phys. h", "wall s"] + stages + ["sum"], rows))
        L.append("")
    L.append("## Commands")
    L.append("")
    for (case, unit), r in runs.items():
        rec = r.get("record") or {}
        L.append(f"- {case}, α in {unit}: `{rec.get('command', 'not run').replace(binary, 'build/bin/mudcrack')}`"
                 f" (rc {rec.get('rc', '–')}, process wall {sr.fmt(rec.get('process_wall_s'), 0)} s, "
                 f"load average before {sr.fmt((rec.get('loadavg_before') or [math.nan])[0], 1)})")
    L.append("")
    with open(os.path.join(args.docs_dir, "validation.md"), "w") as fh:
        fh.write("\n".join(L))
    print("\n".join(L))


if __name__ == "__main__":
    main()
