"""The rows of the paper report (tests/benchmark/paper_report.py): each statement of Tran, Bui & Nguyen that a
run can check, with the paper's value, how one run measures it, and the rule that says whether the seeds'
mean agrees. The paper's numbers are those of docs/parameters.md §1.2; its qualitative statements are quoted
from its discussion of Figs. 13–24 (the text in ../shared/seed/). A row marked `fitted` was a target of the
SR1 calibration (docs/calibration.md): it shows the fit, not a prediction.

A measure takes a run (study_runs.load_run) and returns a float (nan: the run cannot say); a rule takes the
seeds' values and returns (verdict, gap): verdict "agrees", "disagrees" or "–" (no value)."""

import math

import numpy as np

import study_runs as sr

CASE_TITLES = {
    "sr1": "SR1: rectangular mould 251 × 25 × 12.4 mm, w0 = 159.6 %, to w = 18.9 %",
    "sc1": "SC1 (held out): circular mould Ø140 × 5 mm, w0 = 156.7 %, to 40 h (w ≈ 15.1 %)",
}


# ---- measures -------------------------------------------------------------------------------------------

def _summary(run):
    return run["summary"] or {}


def first_break(kind, key):
    def f(run):
        b = (_summary(run).get("first_break") or {}).get(kind)
        return float(b[key]) if b and b.get(key) is not None else math.nan
    return f


def first_break_gap_h(run):
    """Hours from the first soil–boundary to the first soil–soil break."""
    return first_break("soil_soil", "time_h")(run) - first_break("soil_boundary", "time_h")(run)


def macro_line_w(run):
    m = _summary(run).get("first_macro_crack_line")
    return float(m["w_mean_pct"]) if m else math.nan


def macro_block_w(run):
    m = _summary(run).get("first_macro_crack")
    return float(m["w_mean_pct"]) if m else math.nan


def column_at_w(column, w):
    return lambda run: sr.at_w(run, column, w)


def column_at_t(column, t_h):
    return lambda run: sr.at_t(run, column, t_h)


def microcrack_ratio_at_t(t_h):
    def f(run):
        sb = sr.at_t(run, "microcracks_soil_boundary", t_h)
        ss = sr.at_t(run, "microcracks_soil_soil", t_h)
        return sb / ss if ss and ss > 0 else math.nan
    return f


def share_after_t(t_h):
    """Share of all micro-cracks at the end that formed after t [h] (events.csv)."""
    def f(run):
        ev = run["ev"]
        if "time_h" not in ev or len(ev["time_h"]) == 0:
            return math.nan
        if math.isnan(sr.at_t(run, "w_mean_pct", t_h)):  # the run never got there
            return math.nan
        return float(np.count_nonzero(ev["time_h"] > t_h)) / len(ev["time_h"])
    return f


def last_rise_w(column):
    """The mean w at which `column` (a count of the time series) last rose: the count is stable below it."""
    def f(run):
        ts = run["ts"]
        if column not in ts or len(ts[column]) < 2:
            return math.nan
        y, w = ts[column], ts["w_mean_pct"]
        rises = [k for k in range(1, len(y)) if y[k] > y[k - 1]]
        return float(w[rises[-1]]) if rises else math.nan
    return f


def soil_soil_dominates_until_h(run):
    """The first time the soil–boundary count reaches the soil–soil count after soil–soil breaks led (the
    run's end time when it never does)."""
    ts = run["ts"]
    if "microcracks_soil_soil" not in ts:
        return math.nan
    ss, sb, t = ts["microcracks_soil_soil"], ts["microcracks_soil_boundary"], ts["time_h"]
    led = False
    for k in range(len(t)):
        if ss[k] > sb[k]:
            led = True
        elif led and sb[k] >= ss[k]:
            return float(t[k])
    return 0.0 if not led else float(t[-1])


def snapshot(run, w):
    """The observables of the snapshot the run took at the paper's w (None if it has none)."""
    for s in (_summary(run).get("outputs") or {}).get("snapshots", []):
        if s.get("target_w_pct") is not None and abs(float(s["target_w_pct"]) - w) < 1e-6:
            return s.get("observables")
    return None


def final_observables(run):
    return _summary(run).get("observables")


def _observable(run, w, path):
    """The value of the observables at snapshot w (w None: the final state) by a dotted path; None if absent."""
    o = final_observables(run) if w is None else snapshot(run, w)
    for part in path.split("."):
        if not isinstance(o, dict) or part not in o:
            return None
        o = o[part]
    return o


def obs_at(w, path):
    """A number of the observables at snapshot w (w None: the final state), by a dotted path."""
    def f(run):
        o = _observable(run, w, path)
        return float(o) if o is not None else math.nan
    return f


def obs_count(w, path):
    """The length of a list of the observables at snapshot w (w None: the final state)."""
    def f(run):
        o = _observable(run, w, path)
        return float(len(o)) if isinstance(o, list) else math.nan
    return f


def obs_diff(a, b):
    return lambda run: a(run) - b(run)


def water_top_minus_bottom(w):
    """Top bin minus bottom bin of the water profile against depth at snapshot w [points]."""
    def f(run):
        o = snapshot(run, w)
        prof = [v for v in ((o or {}).get("water_profile") or {}).get("w_pct", []) if v is not None]
        return float(prof[-1] - prof[0]) if len(prof) >= 2 else math.nan
    return f


def strip_crack_angle_dev(w):
    """Mean |90° − angle| of the cracks crossing the strip at snapshot w (continuum view) [deg]."""
    def f(run):
        o = (snapshot(run, w) or {}).get("crack_pattern_continuum") or {}
        a = [abs(90.0 - abs(float(c["angle_deg"]))) for c in o.get("strip_cracks", [])]
        return float(np.mean(a)) if a else math.nan
    return f


def last_block_w(run):
    """The mean w of the last rise of the block count (summary.json blocks.rises): no new block below it."""
    rises = (_summary(run).get("blocks") or {}).get("rises") or []
    return float(rises[-1]["w_mean_pct"]) if rises else math.nan


def cracks_cutting_final(run):
    """Cracks that cut the layer into blocks at the end: blocks − 1."""
    b = (_summary(run).get("final") or {}).get("blocks")
    return float(b) - 1.0 if b is not None else math.nan


def angle_share_60_120(run):
    """Share of the crack intersection angles at the end (continuum view) within 60°–120°."""
    o = (final_observables(run) or {}).get("crack_pattern_continuum") or {}
    a = np.asarray(o.get("intersection_angles_deg", []), dtype=float)
    return float(np.mean((a >= 60) & (a <= 120))) if a.size else math.nan


def angle_median(run):
    o = (final_observables(run) or {}).get("crack_pattern_continuum") or {}
    a = o.get("intersection_angles_deg", [])
    return float(np.median(a)) if a else math.nan


def tension_angle_from_long_axis(w):
    """|principal direction of the tensile bond forces − the strip's long axis (x)| at snapshot w [deg]."""
    def f(run):
        a = obs_at(w, "force_network.all.tension.angle_deg")(run)
        return abs(a) if a == a else math.nan
    return f


# ---- rules ----------------------------------------------------------------------------------------------

def _mean(vals):
    v = [x for x in vals if x == x and not math.isinf(x)]
    return float(np.mean(v)) if v else math.nan


def within(target, tol, unit, missing=None):
    """Agrees when the seeds' mean is within ±tol of target. `missing`: the gap text when no seed produced
    the observable although the paper has it (then it disagrees; without it, a row no seed produced has
    no verdict)."""
    def rule(vals):
        m = _mean(vals)
        if m != m:
            return ("disagrees", missing) if missing else ("–", "no seed produced it")
        gap = m - target
        return ("agrees" if abs(gap) <= tol else "disagrees"), f"{gap:+.1f} {unit} (rule: within ±{tol:g} {unit})"
    return rule


def within_factor(target, factor):
    def rule(vals):
        m = _mean(vals)
        if m != m:
            return "–", "no seed produced it"
        r = m / target
        ok = 1 / factor <= r <= factor
        return ("agrees" if ok else "disagrees"), f"× {r:.2f} (rule: within a factor {factor:g})"
    return rule


def every_seed(pred, text):
    """Agrees when the predicate holds in every seed that has a value."""
    def rule(vals):
        v = [x for x in vals if x == x]
        if not v:
            return "–", "no seed produced it"
        n = sum(1 for x in v if pred(x))
        return ("agrees" if n == len(v) else "disagrees"), f"{n} of {len(v)} seeds ({text})"
    return rule


def at_least(limit, unit, missing=None):
    def rule(vals):
        m = _mean(vals)
        if m != m:
            return ("disagrees", missing) if missing else ("–", "no seed produced it")
        return ("agrees" if m >= limit else "disagrees"), f"{m - limit:+.1f} {unit} from the bound {limit:g} (rule: ≥ {limit:g})"
    return rule


def at_most(limit, unit):
    def rule(vals):
        m = _mean(vals)
        if m != m:
            return "–", "no seed produced it"
        return ("agrees" if m <= limit else "disagrees"), f"{m - limit:+.3g} {unit} from the bound {limit:g} (rule: ≤ {limit:g})"
    return rule


def row(case, statement, paper, measure, rule, unit="", nd=2, fitted=False, source=""):
    return dict(case=case, statement=statement, paper=paper, measure=measure, rule=rule, unit=unit, nd=nd,
                fitted=fitted, source=source)


# ---- the rows -------------------------------------------------------------------------------------------

ROWS = [
    # SR1: milestones (the calibration's targets are marked fitted)
    row("sr1", "first soil–boundary micro-crack [h]", "3.7 h (w 149.4 %)", first_break("soil_boundary", "time_h"),
        within(3.7, 1.0, "h"), "h", fitted=True, source="§1.2"),
    row("sr1", "first soil–soil micro-crack [h]", "5.8 h (w 143.6 %)", first_break("soil_soil", "time_h"),
        within(5.8, 1.0, "h"), "h", fitted=True, source="§1.2"),
    row("sr1", "soil–boundary micro-cracks before soil–soil ones [h between them]", "2.1 h",
        first_break_gap_h, every_seed(lambda x: x >= 1.0, "≥ 1 h"), "h", source="§1.2"),
    row("sr1", "first macro-crack: a line of micro-cracks ≥ H on the surface [w %]", "124.2 % (sim) / 127.1 % (exp)",
        macro_line_w, within(124.2, 5.0, "points"), "%", 1, fitted=True, source="§1.2"),
    row("sr1", "first macro-crack: a cut through the upper half making a block [w %]", "124.2 % (sim) / 127.1 % (exp)",
        macro_block_w, within(124.2, 5.0, "points", missing="no block in any seed by the end"), "%", 1,
        source="§1.2"),
    row("sr1", "macro-cracks at 117.6 % (the first and two more)", "3 (sim)", column_at_w("macro_crack_lines", 117.6),
        within(3, 1.5, "lines"), "lines", 1, fitted=True, source="§1.2"),
    row("sr1", "cracks crossing the strip at 117.6 % (continuum view)", "3 (sim)",
        column_at_w("strip_cracks_continuum", 117.6), within(3, 1.5, "cracks"), "cracks", 1, source="§1.2"),
    row("sr1", "w at 20 h [%] (E(t) is fitted to the paper's w(t): a check of the water balance)", "100.7 %",
        column_at_t("w_mean_pct", 20.0), within(100.7, 2.0, "points"), "%", 1, source="§1.2, §2"),
    row("sr1", "soil–boundary / soil–soil micro-cracks at 20 h", "4.1 (11 883 / 2 896)",
        microcrack_ratio_at_t(20.0), within_factor(4.1, 1.25), "", 2, source="§1.2"),
    row("sr1", "soil–soil micro-cracks at 20 h, × 66 468 / 58 398 (the paper's soil particles over ours)", "2 896",
        lambda run: sr.at_t(run, "microcracks_soil_soil", 20.0) * 66468.0 / 58398.0, within_factor(2896, 1.5), "", 0,
        source="§1.2"),
    row("sr1", "share of all micro-cracks formed after 46.1 h (\"new micro-cracks negligible after 46.1 h\")",
        "negligible", share_after_t(46.1), at_most(0.05, ""), "", 3, source="§1.2"),
    row("sr1", "w of the last new block [%] (\"crack count stable by ≈ 92 %\")", "≈ 92 % (exp)",
        last_block_w, at_least(82.0, "points"), "%", 1, source="Fig. 6"),
    row("sr1", "cracks that cut the strip into blocks at the end (blocks − 1)", "5 (exp, final)", cracks_cutting_final,
        within(5, 1.0, "cracks"), "cracks", 1, source="§1.2"),
    row("sr1", "cracks \"relatively parallel to the short edge\": mean deviation of their angle to the long axis from "
        "90° at 100.7 % (continuum view)", "≈ 0°", strip_crack_angle_dev(100.7), at_most(20.0, "°"), "°", 1,
        source="Fig. 6"),
    row("sr1", "at 133.9 %: tensile forces dominate (fraction of intact soil–soil bonds in tension)", "> 0.5",
        obs_at(133.9, "force_network.all.tension.fraction"), every_seed(lambda x: x > 0.5, "> 0.5"), "", 2,
        source="Fig. 18"),
    row("sr1", "at 133.9 %: the tensile forces' preferred direction is the long edge (its angle from x, absolute)", "≈ 0°",
        tension_angle_from_long_axis(133.9), every_seed(lambda x: x <= 30.0, "≤ 30°"), "°", 1, source="Fig. 18"),
    row("sr1", "at 133.9 %: the tensile forces' in-plane anisotropy", "a preferred direction",
        obs_at(133.9, "force_network.all.tension.anisotropy"), every_seed(lambda x: x >= 0.05, "≥ 0.05"), "", 3,
        source="Fig. 18"),
    row("sr1", "at 100.7 %: the tensile direction unchanged (its angle from x, absolute)", "≈ 0°",
        tension_angle_from_long_axis(100.7), every_seed(lambda x: x <= 30.0, "≤ 30°"), "°", 1, source="Fig. 18"),
    row("sr1", "at 100.7 %: compression at crack lips (compressive fraction near lips − in block interiors)", "> 0",
        obs_diff(obs_at(100.7, "force_network.near_lips.compression.fraction"),
                 obs_at(100.7, "force_network.interiors.compression.fraction")),
        every_seed(lambda x: x > 0, "> 0"), "", 3, source="Fig. 18"),
    row("sr1", "compression gradually dominates: compressive fraction at 41.5 % − at 133.9 %", "> 0",
        obs_diff(obs_at(41.5, "force_network.all.compression.fraction"),
                 obs_at(133.9, "force_network.all.compression.fraction")),
        every_seed(lambda x: x > 0, "> 0"), "", 3, source="Fig. 18"),
    row("sr1", "at 18.9 %: compression dominates the entire sample (compressive fraction, all bonds)", "> 0.5",
        obs_at(18.9, "force_network.all.compression.fraction"), every_seed(lambda x: x > 0.5, "> 0.5"), "", 2,
        source="Fig. 18"),
    row("sr1", "at 18.9 %: … and in the block interiors", "> 0.5",
        obs_at(18.9, "force_network.interiors.compression.fraction"), every_seed(lambda x: x > 0.5, "> 0.5"), "", 2,
        source="Fig. 18"),
    row("sr1", "at 96.5 %: the top drier than the bottom (top − bottom bin of the profile) [points]", "< 0",
        water_top_minus_bottom(96.5), every_seed(lambda x: x < 0, "< 0"), "points", 1, source="Fig. 19b"),
    # SC1: held out, never a target
    row("sc1", "first soil–boundary micro-crack [h]", "≈ 3.4 h (≈ 135 %)", first_break("soil_boundary", "time_h"),
        within(3.4, 1.0, "h"), "h", source="§1.2"),
    row("sc1", "first soil–soil micro-crack [h]", "≈ 3.4 h (≈ 135 %)", first_break("soil_soil", "time_h"),
        within(3.4, 1.0, "h"), "h", source="§1.2"),
    row("sc1", "soil–soil micro-cracks outnumber soil–boundary ones until [h] (the run's end: to the end)", "6.3 h", soil_soil_dominates_until_h,
        within(6.3, 2.0, "h"), "h", source="§1.2"),
    row("sc1", "first macro-crack: a line of micro-cracks ≥ H on the surface [w %]", "126.8 % (sim) / 122.7 % (exp)",
        macro_line_w, within(126.8, 5.0, "points"), "%", 1, source="§1.2"),
    row("sc1", "first macro-crack: a cut through the upper half making a block [w %]", "126.8 % (sim) / 122.7 % (exp)",
        macro_block_w, within(126.8, 5.0, "points", missing="no block in any seed by the end"), "%", 1,
        source="§1.2"),
    row("sc1", "w at 20 h [%] (E(t) fitted to the paper's w(t))", "47.0 %", column_at_t("w_mean_pct", 20.0),
        within(47.0, 2.0, "points"), "%", 1, source="§2"),
    row("sc1", "share of all micro-cracks formed after 20 h (\"few new micro-cracks after about 20 h\")", "few",
        share_after_t(20.0), at_most(0.10, ""), "", 3, source="§1.2"),
    row("sc1", "w below which no new soil cell appears [%] (\"crack count stable by ≈ 80 %\")", "≈ 80 % (exp)",
        last_rise_w("soil_cells_continuum"), at_least(70.0, "points", missing="no soil cell ever separates"), "%", 1,
        source="Fig. 6"),
    row("sc1", "crack intersection angles at the end: share within 60°–120°", "\"from more than 60° to around 120°\"",
        angle_share_60_120, every_seed(lambda x: x >= 0.5, "≥ 0.5"), "", 2, source="Fig. 20"),
    row("sc1", "crack intersection angles at the end: median [deg]", "60°–120°", angle_median,
        every_seed(lambda x: 60 <= x <= 120, "in 60°–120°"), "°", 0, source="Fig. 20"),
    row("sc1", "at 128.2 %: most forces tensile (fraction in tension)", "> 0.5",
        obs_at(128.2, "force_network.all.tension.fraction"), every_seed(lambda x: x > 0.5, "> 0.5"), "", 2,
        source="Fig. 23"),
    row("sc1", "at 128.2 %: no clear preferred direction of tension (in-plane anisotropy)", "small",
        obs_at(128.2, "force_network.all.tension.anisotropy"), every_seed(lambda x: x < 0.1, "< 0.1"), "", 3,
        source="Fig. 23"),
    row("sc1", "at 115.3 %: compression at crack lips (compressive fraction near lips − interiors)", "> 0",
        obs_diff(obs_at(115.3, "force_network.near_lips.compression.fraction"),
                 obs_at(115.3, "force_network.interiors.compression.fraction")),
        every_seed(lambda x: x > 0, "> 0"), "", 3, source="Fig. 23"),
    row("sc1", "w at the end of the drying, 40 h [%] (E(t) ends at 38.8 h)", "15.1 %",
        lambda run: float((_summary(run).get("final") or {}).get("w_mean_pct", math.nan)),
        within(15.1, 2.0, "points"), "%", 1, source="§1.2"),
    row("sc1", "at the end (the paper's 15.1 %): the network fairly isotropic (compressive in-plane anisotropy)",
        "small", obs_at(None, "force_network.all.compression.anisotropy"), every_seed(lambda x: x < 0.1, "< 0.1"), "", 3,
        source="Fig. 23"),
    row("sc1", "at the end: … (tensile in-plane anisotropy)", "small",
        obs_at(None, "force_network.all.tension.anisotropy"), every_seed(lambda x: x < 0.1, "< 0.1"), "", 3,
        source="Fig. 23"),
    row("sc1", "at 71.6 %: water lower near the surface than deeper (top − bottom bin) [points]", "< 0",
        water_top_minus_bottom(71.6), every_seed(lambda x: x < 0, "< 0"), "points", 1, source="Fig. 24b"),
    row("sc1", "at 71.6 %: concave-up curling (edges over the centre) [mm]", "> 0",
        column_at_w("curling_mm", 71.6), every_seed(lambda x: x > 0, "> 0"), "mm", 2, source="Fig. 24b"),
]

# What the report shows of ours that the paper gives no number for (no verdict).
OURS_ONLY = [
    ("sr1", "mean crack width at the end [mm]", obs_at(None, "crack_pattern_continuum.mean_width_mm")),
    ("sr1", "open fraction of the mould at the end (continuum CIF)", obs_at(None, "crack_pattern_continuum.open_fraction")),
    ("sr1", "blocks at the end", lambda run: float((_summary(run).get("final") or {}).get("blocks", math.nan))),
    ("sr1", "cracks crossing the strip at 100.7 % (continuum view)", obs_count(100.7, "crack_pattern_continuum.strip_cracks")),
    ("sc1", "soil cells at the end (continuum view)", obs_at(None, "crack_pattern_continuum.soil_cells")),
    ("sc1", "median soil-cell area at the end [mm²]",
     lambda run: float(np.median((final_observables(run) or {}).get("crack_pattern_continuum", {}).get("cell_area_mm2") or [math.nan]))),
    ("sc1", "mean crack width at the end [mm]", obs_at(None, "crack_pattern_continuum.mean_width_mm")),
    ("sc1", "open fraction of the mould at the end (continuum CIF)", obs_at(None, "crack_pattern_continuum.open_fraction")),
    ("sc1", "blocks at the end", lambda run: float((_summary(run).get("final") or {}).get("blocks", math.nan))),
]
