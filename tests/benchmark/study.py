#!/usr/bin/python3
"""Speed against error: runs a preset over a grid of speed knobs and measures each run's wall time and its
error against a reference run (the finest setting).

Design: one knob at a time around the base case (the preset as it is, plus --base overrides); the reference
is the base with every knob at its finest (--reference overrides); --combo adds named points that change
several knobs at once (candidates for a `fidelity` bundle); --seeds adds base runs with other packing seeds,
whose errors are the noise floor every other error must be read against.

Per run (all from the run's summary.json, timeseries.csv and events.csv):
  w at the first macro-crack           |Δ| in percentage points (pp)
  final number of blocks               |Δ| in blocks
  crack intensity factor at w*         |Δ| (CIF is an area fraction)
  micro-cracks by type at w*           relative error of the broken fraction of that type's bonds (so that
                                       runs of different resolution compare)
  w(t)                                 max |Δ w_mean| over the common time span, pp
  top/bottom w at w*                   max of |Δ w_top|, |Δ w_bottom|, pp
  score                                max over the above of error/tolerance (TOLERANCES below); ≤ 1 means
                                       within every tolerance. Metrics whose seed-to-seed noise (the --seeds
                                       runs against the base) exceeds their tolerance are left out of the score
                                       (--score-metrics overrides). A failed run scores ∞; a run with no
                                       macro-crack where the reference has one (or the reverse) has an ∞ error.
Wall time: summary.json wall_seconds (the simulation: from the first output to the summary; the scene
build and packing are outside it) and the process wall time.

Outputs (in --docs-dir, default the repository's docs/):
  data/study_<tag>.csv            one row per run
  data/study_<tag>_stages.csv     per run, wall seconds per physical hour in each engine stage
  data/study_<tag>.md             the Markdown tables
  figures/study_<tag>.png         wall time against error, Pareto-optimal runs marked
  speed-vs-error.md               the tables replace the block between <!-- study:<tag>:begin/end -->

Examples:
  /usr/bin/python3 tests/benchmark/study.py --preset demo
  /usr/bin/python3 tests/benchmark/study.py --preset demo --quick --docs-dir "$(mktemp -d)"
  /usr/bin/python3 tests/benchmark/study.py --preset sr1 --base resolution=0.4 --reference resolution=0.6 \
      --grid coupling.radius_threshold=3e-4,1e-3 --tag sr1-coarse
Runs are kept in --runs-dir (default mudcrack-study/<tag> in the system's temporary directory) and reused when the command is the same
(--rerun forces new runs).
"""

import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_runs as sr  # noqa: E402

# What counts as "acceptably close to the reference" per metric: the score divides each error by these.
TOLERANCES = {
    "e_w_fmc_pp": 3.0,        # issue 7: the quick setting's first-macro-crack w within 3 pp
    "e_blocks": 1.0,          # one block more or fewer
    "e_cif": 0.02,            # CIF (area fraction)
    "e_mc_rel": 0.25,         # broken fraction of soil–soil or soil–boundary bonds, relative
    "e_wt_pp": 1.0,           # w(t), pp
    "e_topbot_pp": 2.0,       # top/bottom w at w*, pp
}

# Per preset: the knob grid (one at a time around the base), the reference (finest setting), w* and combos.
PRESETS = {
    "demo": {
        # the preset: resolution 0.8, Δr/r 4e-3, relax tolerance 1e-2, local damping, Fn 0.5, 1 thread; the
        # study runs it on to w = 100 % (--base stop.end_w_pct=100) so that most packings crack
        "grid": [
            "resolution=0.6,1.0,1.2",
            "geometry.dimension=2",
            "coupling.radius_threshold=1e-3,2e-3,8e-3,1.6e-2",
            "motion.relax_tolerance=1e-3,3e-3,3e-2,1e-1",
            "motion.relaxation=density-scaling,fire",
            "hydraulics.fourier_number=0.25,1.0",
            "fidelity=quick",
            "threads=2",
        ],
        "reference": ["fidelity=reference", "hydraulics.fourier_number=0.25"],
        "at_w": 110.0,
        "seeds": [2, 3, 4, 5],
        "combos": ["fire+Δr/r 8e-3:motion.relaxation=fire;coupling.radius_threshold=8e-3",
                   "fire+tol 3e-2:motion.relaxation=fire;motion.relax_tolerance=3e-2",
                   "fire+Δr/r 8e-3+tol 3e-2:motion.relaxation=fire;coupling.radius_threshold=8e-3;motion.relax_tolerance=3e-2"],
        "quick_grid": ["resolution=0.6", "coupling.radius_threshold=8e-3"],
        "quick_reference": ["coupling.radius_threshold=2e-3"],
    },
    "sr1": {
        "grid": ["coupling.radius_threshold=3e-4,1e-3", "motion.relax_tolerance=3e-3,1e-2"],
        "reference": ["coupling.radius_threshold=3e-5", "motion.relax_tolerance=3e-4"],
        "at_w": 100.7,
        "seeds": [],
        "combos": [],
        "quick_grid": ["coupling.radius_threshold=1e-3"],
        "quick_reference": [],
    },
    "sc1": {
        "grid": ["coupling.radius_threshold=3e-4,1e-3", "motion.relax_tolerance=3e-3,1e-2"],
        "reference": ["coupling.radius_threshold=3e-5", "motion.relax_tolerance=3e-4"],
        "at_w": 71.6,
        "seeds": [],
        "combos": [],
        "quick_grid": ["coupling.radius_threshold=1e-3"],
        "quick_reference": [],
    },
}
GENERIC = {"grid": ["coupling.radius_threshold=3e-4,1e-3", "motion.relax_tolerance=3e-3,1e-2"],
           "reference": ["coupling.radius_threshold=3e-5", "motion.relax_tolerance=3e-4"], "at_w": 100.0,
           "seeds": [], "combos": [], "quick_grid": ["coupling.radius_threshold=1e-3"], "quick_reference": []}

KNOB_LABELS = {
    "resolution": "resolution",
    "geometry.dimension": "dimension",
    "coupling.radius_threshold": "Δr/r threshold",
    "motion.relax_tolerance": "relax tol",
    "motion.relaxation": "relaxation",
    "hydraulics.fourier_number": "Fn",
    "hydraulics.max_step_s": "max Δt_h",
    "threads": "threads",
    "seed": "seed",
    "fidelity": "fidelity",
}


def parse_assign(s):
    if "=" not in s:
        sys.exit(f"error: expected field=value, got {s!r}")
    k, v = s.split("=", 1)
    return k.strip(), v.strip()


def slug(overrides):
    if not overrides:
        return "base"
    return "__".join(f"{k}={v}" for k, v in overrides).replace("/", "_per_")


class Point:
    """One run of the study: a name, the knob it varies (or 'base', 'reference', 'combo', 'seed'), the
    overrides on top of the base, and the thread count."""

    def __init__(self, name, kind, overrides, threads, knob=None, value=None):
        self.name, self.kind, self.overrides, self.threads = name, kind, overrides, threads
        self.knob, self.value = knob, value
        self.run = None
        self.record = None


def build_points(args, spec, base_case):
    base_sets = [parse_assign(s) for s in args.base]
    points = [Point("base", "base", [], args.threads)]
    ref_over = [parse_assign(s) for s in (args.reference if args.reference is not None else spec["reference"])]
    ref_over = [(k, v) for k, v in ref_over if str(sr.get_field(base_case, k)) != v]
    ref_threads = args.threads
    points.append(Point("reference", "reference", ref_over, ref_threads))
    grid = args.grid if args.grid else spec["grid"]
    for g in grid:
        knob, values = parse_assign(g)
        for v in [x.strip() for x in values.split(",") if x.strip()]:
            if knob == "threads":
                if int(v) == args.threads:
                    continue
                points.append(Point(f"threads={v}", "knob", [], int(v), knob, v))
                continue
            cur = sr.get_field(base_case, knob)
            if cur is not None and _same(cur, v):
                continue  # that is the base point
            points.append(Point(f"{KNOB_LABELS.get(knob, knob)}={v}", "knob", [(knob, v)], args.threads, knob, v))
    for c in args.combo if args.combo else spec["combos"]:
        name, _, sets = c.partition(":")
        over = [parse_assign(x) for x in sets.split(";") if x.strip()]
        points.append(Point(name, "combo", over, args.threads))
    for sd in (args.seeds if args.seeds is not None else spec["seeds"]):
        points.append(Point(f"seed={sd}", "seed", [("seed", str(sd))], args.threads, "seed", str(sd)))
    # dedup by (overrides, threads); keep the first name
    seen, out = set(), []
    for p in points:
        key = (tuple(sorted(p.overrides)), p.threads)
        if key in seen:
            continue
        seen.add(key)
        out.append(p)
    return base_sets, out


def _same(cur, v):
    try:
        return abs(float(cur) - float(v)) <= 1e-12 * max(1.0, abs(float(cur)))
    except (TypeError, ValueError):
        return str(cur) == v


def metrics(run, at_w):
    m = {}
    m["status"] = (run["summary"] or {}).get("status", {}).get("code", "missing")
    m["particles_soil"] = (run["summary"] or {}).get("particles", {}).get("soil", math.nan)
    m["particles_total"] = (run["summary"] or {}).get("particles", {}).get("total", math.nan)
    m["sim_wall_s"] = sr.sim_wall(run)
    m["process_wall_s"] = (run["record"] or {}).get("process_wall_s", math.nan)
    m["process_cpu_s"] = (run["record"] or {}).get("process_cpu_s", math.nan)
    m["cost_s"] = m["process_cpu_s"] if COST[0] == "cpu" else m["sim_wall_s"]
    m["load_before"] = ((run["record"] or {}).get("loadavg_before") or [math.nan])[0]
    m["load_after"] = ((run["record"] or {}).get("loadavg_after") or [math.nan])[0]
    s = run["summary"] or {}
    m["final_time_h"] = s.get("final", {}).get("time_h", math.nan)
    m["final_w_pct"] = s.get("final", {}).get("w_mean_pct", math.nan)
    m["mech_steps"] = s.get("steps", {}).get("mechanical", math.nan)
    m["relaxations"] = s.get("steps", {}).get("relaxations", math.nan)
    m["hyd_steps"] = s.get("steps", {}).get("hydraulic", math.nan)
    m["w_fmc_pct"] = sr.first_macro_w(run)
    m["blocks"] = sr.final_blocks(run)
    m["cif_at_w"] = sr.at_w(run, "cif", at_w)
    m["w_top_at_w"] = sr.at_w(run, "w_top_pct", at_w)
    m["w_bottom_at_w"] = sr.at_w(run, "w_bottom_pct", at_w)
    reached = not math.isnan(sr.time_at_w(run, at_w))
    for t, key in (("soil-soil", "ss"), ("soil-boundary", "sb")):
        n = sr.events_until(run, t, w=at_w) if reached else math.nan
        nb = sr.bond_count(run, "soil_soil" if key == "ss" else "soil_boundary")
        m[f"mc_{key}_at_w"] = n
        m[f"mc_{key}_frac_at_w"] = n / nb if nb and not math.isnan(n) else math.nan
    m["ok"] = sr.ok(run) and reached
    return m


def errors(m, run, r, refrun):
    """The errors of a run (metrics m, outputs run) against a reference (metrics r, outputs refrun)."""
    e = {}
    e["e_w_fmc_pp"] = _absdiff(m["w_fmc_pct"], r["w_fmc_pct"], missing_is_inf=True)
    e["e_blocks"] = _absdiff(m["blocks"], r["blocks"])
    e["e_cif"] = _absdiff(m["cif_at_w"], r["cif_at_w"])
    e_ss = _reldiff(m["mc_ss_frac_at_w"], r["mc_ss_frac_at_w"])
    e_sb = _reldiff(m["mc_sb_frac_at_w"], r["mc_sb_frac_at_w"])
    e["e_mc_ss_rel"], e["e_mc_sb_rel"] = e_ss, e_sb
    e["e_mc_rel"] = _nanmax([e_ss, e_sb])
    e["e_wt_pp"] = sr.wt_max_deviation(run, refrun)
    e["e_topbot_pp"] = _nanmax([_absdiff(m["w_top_at_w"], r["w_top_at_w"]),
                                _absdiff(m["w_bottom_at_w"], r["w_bottom_at_w"])])
    return e


def score(m, keys):
    """max over `keys` of error ÷ tolerance; ∞ for a failed run or one that never reached w*."""
    if not m.get("ok"):
        return math.inf
    parts = []
    for k in keys:
        v = m[k]
        parts.append(math.inf if math.isinf(v) else (v / TOLERANCES[k] if not math.isnan(v) else math.nan))
    return _nanmax(parts)


def _absdiff(a, b, missing_is_inf=False):
    if math.isnan(a) and math.isnan(b):
        return 0.0 if missing_is_inf else math.nan
    if math.isnan(a) or math.isnan(b):
        return math.inf if missing_is_inf else math.nan
    return abs(a - b)


def _reldiff(a, b):
    if math.isnan(a) or math.isnan(b):
        return math.nan
    if b == 0:
        return 0.0 if a == 0 else math.inf
    return abs(a - b) / b


def _nanmax(vals):
    vals = [v for v in vals if not (isinstance(v, float) and math.isnan(v))]
    return max(vals) if vals else math.nan


def pareto(points):
    """Names of runs not dominated in (cost, score): no other run is at least as fast and as accurate
    and strictly better in one."""
    ok = [p for p in points if not math.isinf(p.m.get("score", math.inf)) and not math.isnan(p.m.get("score", math.nan))]
    front = set()
    for p in ok:
        dominated = False
        for q in ok:
            if q is p:
                continue
            if (q.m["cost_s"] <= p.m["cost_s"] and q.m["score"] <= p.m["score"]
                    and (q.m["cost_s"] < p.m["cost_s"] or q.m["score"] < p.m["score"])):
                dominated = True
                break
        if not dominated:
            front.add(p.name)
    return front


CSV_COLS = ["name", "kind", "knob", "value", "overrides", "threads", "status", "particles_soil", "particles_total",
            "sim_wall_s", "process_wall_s", "process_cpu_s", "load_before", "load_after", "final_time_h", "final_w_pct",
            "hyd_steps", "relaxations", "mech_steps", "w_fmc_pct", "blocks", "cif_at_w", "mc_ss_at_w", "mc_sb_at_w",
            "mc_ss_frac_at_w", "mc_sb_frac_at_w", "w_top_at_w", "w_bottom_at_w", "e_w_fmc_pp", "e_blocks", "e_cif",
            "e_mc_ss_rel", "e_mc_sb_rel", "e_mc_rel", "e_wt_pp", "e_topbot_pp", "score", "pareto", "command"]


def write_csv(path, points, front):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(CSV_COLS)
        for p in points:
            row = []
            for c in CSV_COLS:
                if c == "name":
                    row.append(p.name)
                elif c == "kind":
                    row.append(p.kind)
                elif c == "knob":
                    row.append(p.knob or "")
                elif c == "value":
                    row.append(p.value or "")
                elif c == "overrides":
                    row.append(";".join(f"{k}={v}" for k, v in p.overrides))
                elif c == "threads":
                    row.append(p.threads)
                elif c == "pareto":
                    row.append(int(p.name in front))
                elif c == "command":
                    row.append((p.record or {}).get("command", ""))
                else:
                    v = p.m.get(c, "")
                    row.append(f"{v:.6g}" if isinstance(v, float) else v)
            w.writerow(row)


def write_stage_csv(path, points):
    stages = []
    for p in points:
        for k in sr.stage_seconds_per_hour(p.run):
            if k not in stages:
                stages.append(k)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["name", "final_time_h", "sim_wall_s"] + [f"{s}_s_per_h" for s in stages])
        for p in points:
            per = sr.stage_seconds_per_hour(p.run)
            w.writerow([p.name, f"{p.m['final_time_h']:.4g}", f"{p.m['sim_wall_s']:.4g}"] +
                       [f"{per.get(s, math.nan):.4g}" for s in stages])
    return stages


def markdown(args, tag, points, front, ref, at_w, base_sets, stages):
    f = sr.fmt
    lines = []
    base = next(p for p in points if p.kind == "base")
    refp = next(p for p in points if p.kind == "reference")
    lines.append(f"Study `{tag}`: preset `{args.preset}`, base overrides "
                 f"`{' '.join('--set ' + k + '=' + v for k, v in base_sets) or '(none)'}`, threads {args.threads}, "
                 f"w* = {at_w:g} %. Reference: `{slug(refp.overrides)}` "
                 f"({f(refp.m['particles_soil'], 0)} soil particles, {f(refp.m['sim_wall_s'], 1)} s). "
                 f"Base: {f(base.m['particles_soil'], 0)} soil particles, {f(base.m['sim_wall_s'], 1)} s.")
    lines.append("")
    lines.append("Command: `/usr/bin/python3 tests/benchmark/study.py " + " ".join(args.argv) + "`")
    lines.append("")
    hdr = ["run", "soil particles", "wall s", "CPU s", f"× cheaper than ref ({args.cost})", "w 1st macro %", "Δ pp", "blocks", "Δ",
           f"CIF@{at_w:g}", "Δ", "ss/sb broken @w* ‰", "rel Δ ss / sb", "w(t) max Δ pp", "top/bot Δ pp", "score",
           "Pareto"]
    rows = []
    for p in points:
        m = p.m
        speed = refp.m["cost_s"] / m["cost_s"] if m["cost_s"] and not math.isnan(m["cost_s"]) else math.nan
        name = f"**{p.name}**" if p.kind in ("base", "reference") else p.name
        if not sr.ok(p.run):
            name += f" ({m['status']})"
        rows.append([name, f(m["particles_soil"], 0), f(m["sim_wall_s"], 1), f(m["process_cpu_s"], 1), f(speed, 2), f(m["w_fmc_pct"], 1),
                     f(m.get("e_w_fmc_pp"), 1), f(m["blocks"], 0), f(m.get("e_blocks"), 0), f(m["cif_at_w"], 3),
                     f(m.get("e_cif"), 3),
                     f"{f(1e3 * m['mc_ss_frac_at_w'], 1)} / {f(1e3 * m['mc_sb_frac_at_w'], 1)}",
                     f"{f(m.get('e_mc_ss_rel'), 2)} / {f(m.get('e_mc_sb_rel'), 2)}", f(m.get("e_wt_pp"), 2),
                     f(m.get("e_topbot_pp"), 2), f(m.get("score"), 2), "●" if p.name in front else ""])
    lines.append(sr.md_table(hdr, rows))
    lines.append("")
    if any(not math.isnan(v) for v in args.noise.values()):
        lines.append("Noise floor — the largest error of a seed run (same knobs, another packing) against the base: " +
                     ", ".join(f"{k} {f(v, 2)} (tolerance {TOLERANCES[k]:g})" for k, v in args.noise.items()) + ".")
        lines.append("")
    lines.append("Score = max over " + ", ".join(args.score_keys) + " of error ÷ tolerance (" +
                 ", ".join(f"{k} {v:g}" for k, v in TOLERANCES.items()) + ")" +
                 (f"; left out of the score because the seed-to-seed noise exceeds their tolerance: "
                  f"{', '.join(args.excluded)} (still in the table)" if args.excluded else "") +
                 "; ∞: failed or w* not reached; an error of ∞: a macro-crack in only one of the run and the reference. "
                 f"● Pareto-optimal in ({args.cost} time, score). Load average (1 min) before the runs: " +
                 ", ".join(f"{f(p.m['load_before'], 1)}" for p in points) + f" ({os.cpu_count()} cores).")
    lines.append("")
    if stages:
        lines.append("Wall seconds per physical hour, per engine stage (summary.json `stage_seconds` ÷ final time):")
        lines.append("")
        hdr = ["run", "phys. h", "wall s"] + stages
        rows = []
        for p in points:
            per = sr.stage_seconds_per_hour(p.run)
            rows.append([p.name, f(p.m["final_time_h"], 2), f(p.m["sim_wall_s"], 1)] + [f(per.get(s), 2) for s in stages])
        lines.append(sr.md_table(hdr, rows))
        lines.append("")
    lines.append("Steps: " + "; ".join(f"{p.name}: {f(p.m['hyd_steps'], 0)} hydraulic, {f(p.m['relaxations'], 0)} "
                                        f"relaxations, {f(p.m['mech_steps'], 0)} mechanical" for p in points) + ".")
    return "\n".join(lines) + "\n"


COST = ["wall"]
COST_LABEL = {"wall": "simulation wall time (s)", "cpu": "process CPU time (s)"}


def plot(path, tag, points, front):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    knobs = sorted({p.knob or p.kind for p in points})
    cmap = plt.get_cmap("tab10")
    color = {k: cmap(i % 10) for i, k in enumerate(knobs)}
    panels = [("score", "score (max error ÷ tolerance)"), ("e_w_fmc_pp", "|Δ w at 1st macro-crack| (pp)"),
              ("e_blocks", "|Δ final blocks|"), ("e_cif", "|Δ CIF| at w*"),
              ("e_mc_rel", "micro-crack fraction at w*, max rel. error"), ("e_wt_pp", "max |Δ w(t)| (pp)"),
              ("e_topbot_pp", "max |Δ w top|, |Δ w bottom| at w* (pp)")]
    fig, axes = plt.subplots(2, 4, figsize=(18, 8.5))
    for ax, (key, label) in zip(axes.flat, panels):
        for p in points:
            x, y = p.m.get("cost_s", math.nan), p.m.get(key, math.nan)
            if math.isnan(x):
                continue
            k = p.knob or p.kind
            if math.isnan(y) or math.isinf(y):
                ax.annotate(p.name + (" (∞)" if math.isinf(y) else " (–)"), (x, 0), fontsize=6, color="red",
                            rotation=60, xycoords=("data", "axes fraction"))
                continue
            marker = "*" if p.kind == "reference" else ("s" if p.kind == "base" else "o")
            ax.scatter([x], [y], color=color[k], marker=marker, s=90 if p.kind != "knob" else 35, zorder=3,
                       edgecolors="black" if (p.name in front and key == "score") else "none", linewidths=1.5)
            ax.annotate(p.name, (x, y), fontsize=6, xytext=(3, 3), textcoords="offset points")
        if key == "score":
            fr = sorted([p for p in points if p.name in front], key=lambda p: p.m["cost_s"])
            if fr:
                ax.step([p.m["cost_s"] for p in fr], [p.m["score"] for p in fr], where="post", color="black",
                        lw=1, ls="--", label="Pareto front")
            ax.axhline(1.0, color="grey", lw=0.8, ls=":", label="every metric at its tolerance")
            ax.legend(fontsize=7)
        lin = {"score": 0.1, "e_cif": 1e-3, "e_mc_rel": 0.01}.get(key, 0.1)
        ax.set_yscale("symlog", linthresh=lin)
        finite = [p.m.get(key) for p in points if isinstance(p.m.get(key), float) and math.isfinite(p.m.get(key))]
        ax.set_ylim(0, max([lin] + finite) * 2.0)
        ax.set_xscale("log")
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
        ax.set_xlabel(COST_LABEL[COST[0]])
        ax.set_ylabel(label, fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
    axes.flat[-1].axis("off")
    handles = [plt.Line2D([], [], marker="o", ls="", color=color[k], label=k) for k in knobs]
    fig.legend(handles=handles, loc="upper center", ncol=min(len(knobs), 6), fontsize=8)
    fig.suptitle(f"speed against error: {tag} (■ base, ★ reference, black edge: Pareto-optimal)", y=0.94)
    fig.tight_layout(rect=(0, 0, 1, 0.92))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--preset", default="demo", help="preset (or case file) to study (default demo)")
    ap.add_argument("--tag", help="name of the outputs (default: the preset, + '-quick' with --quick)")
    ap.add_argument("--mudcrack", help="mudcrack binary (default $MUDCRACK_BIN or build/bin/mudcrack)")
    ap.add_argument("--grid", action="append", help="knob=v1,v2,... (repeatable; replaces the preset's grid). "
                    "Knobs: any case field (resolution, geometry.dimension, coupling.radius_threshold, "
                    "motion.relax_tolerance, motion.relaxation, hydraulics.fourier_number, ...) or threads")
    ap.add_argument("--base", action="append", default=[], help="field=value applied to every run (repeatable)")
    ap.add_argument("--reference", action="append", help="field=value of the reference on top of the base "
                    "(repeatable; replaces the preset's reference)")
    ap.add_argument("--combo", action="append", help="NAME:field=v;field=v a point changing several knobs")
    ap.add_argument("--seeds", type=lambda s: [int(x) for x in s.split(",") if x], help="extra base runs with these seeds")
    ap.add_argument("--at-w", type=float, help="the fixed mean w [%%] for CIF, micro-cracks and top/bottom w")
    ap.add_argument("--threads", type=int, help="engine threads of every run (default: the preset's, 2 when it "
                    "says 0)")
    ap.add_argument("--cost", choices=["wall", "cpu"], default="wall", help="what the Pareto front and the plot "
                    "use as the price of a run: summary.json wall_seconds (default) or the process CPU seconds "
                    "(steadier on a shared machine; equal to wall time for one thread on an idle machine)")
    ap.add_argument("--quick", action="store_true", help="a small grid for a smoke run")
    ap.add_argument("--score-metrics", type=lambda x: x.split(","), help="comma-separated error columns that "
                    "enter the score (default: every metric whose seed-to-seed noise is within its tolerance)")
    ap.add_argument("--runs-dir", help="where the runs go (default mudcrack-study/<tag> in the system's temporary directory)")
    ap.add_argument("--docs-dir", default=os.path.join(sr.REPO, "docs"), help="where data/, figures/ and "
                    "speed-vs-error.md are written (default the repository's docs/)")
    ap.add_argument("--timeout", type=float, default=None, help="kill a run after this many seconds")
    ap.add_argument("--rerun", action="store_true", help="run again even where a finished run exists")
    ap.add_argument("--report-only", action="store_true", help="no new runs: report the runs already there")
    ap.add_argument("--run-missing", action="store_true", help="report the finished runs already there whatever "
                    "build made them, and run only the points that have none (a point added to a committed study)")
    ap.add_argument("--no-speed-doc", action="store_true", help="do not touch speed-vs-error.md")
    args = ap.parse_args()
    args.argv = sys.argv[1:]

    binary = sr.find_mudcrack(args.mudcrack)
    spec = dict(PRESETS.get(args.preset, GENERIC))
    if args.quick:
        spec["grid"], spec["reference"], spec["seeds"] = spec["quick_grid"], spec["quick_reference"], []
    tag = args.tag or (args.preset + ("-quick" if args.quick else ""))
    at_w = args.at_w if args.at_w is not None else spec["at_w"]
    runs_dir = args.runs_dir or sr.scratch_dir("mudcrack-study", tag)
    base_case = sr.preset_case(binary, args.preset, args.base)
    COST[0] = args.cost
    if args.threads is None:
        args.threads = int(base_case.get("threads", 0)) or 2
    base_sets, points = build_points(args, spec, base_case)

    print(f"study {tag}: {len(points)} runs in {runs_dir}")
    for p in points:
        sets = [f"{k}={v}" for k, v in base_sets] + [f"{k}={v}" for k, v in p.overrides]
        out = os.path.join(runs_dir, slug(p.overrides) + (f"__threads={p.threads}" if p.threads != args.threads else ""))
        print(f"[{p.name}]")
        done = os.path.exists(os.path.join(out, "summary.json")) and os.path.exists(os.path.join(out, sr.RUN_RECORD))
        if args.report_only or (args.run_missing and done):
            p.record = sr.load_run(out)["record"]
        else:
            p.record = sr.run_case(binary, args.preset, out, sets, p.threads, args.timeout, args.rerun)
        p.run = sr.load_run(out)

    for p in points:
        p.m = metrics(p.run, at_w)
    refp = next(p for p in points if p.kind == "reference")
    base = next(p for p in points if p.kind == "base")
    for p in points:
        p.m.update(errors(p.m, p.run, refp.m, refp.run))
    # the noise floor: the seed runs against the base (same knobs, another packing)
    seeds = [p for p in points if p.kind == "seed" and p.m["ok"]]
    noise = {}
    for k in TOLERANCES:
        vals = [errors(p.m, p.run, base.m, base.run)[k] for p in seeds]
        noise[k] = _nanmax(vals) if vals else math.nan
    if args.score_metrics:
        keys = args.score_metrics
    else:
        keys = [k for k in TOLERANCES if not (noise[k] > TOLERANCES[k])]
    excluded = [k for k in TOLERANCES if k not in keys]
    for p in points:
        p.m["score"] = score(p.m, keys)
    args.noise, args.score_keys, args.excluded = noise, keys, excluded
    front = pareto(points)

    os.makedirs(os.path.join(args.docs_dir, "data"), exist_ok=True)
    os.makedirs(os.path.join(args.docs_dir, "figures"), exist_ok=True)
    write_csv(os.path.join(args.docs_dir, "data", f"study_{tag}.csv"), points, front)
    stages = write_stage_csv(os.path.join(args.docs_dir, "data", f"study_{tag}_stages.csv"), points)
    md = markdown(args, tag, points, front, None, at_w, base_sets, stages)
    md += f"\n![speed against error, {tag}](figures/study_{tag}.png)\n"
    with open(os.path.join(args.docs_dir, "data", f"study_{tag}.md"), "w") as f:
        f.write(md.replace("](figures/", "](../figures/"))
    plot(os.path.join(args.docs_dir, "figures", f"study_{tag}.png"), tag, points, front)
    if not args.no_speed_doc:
        sr.replace_block(os.path.join(args.docs_dir, "speed-vs-error.md"), f"study:{tag}", md)
    print(md)


if __name__ == "__main__":
    main()
