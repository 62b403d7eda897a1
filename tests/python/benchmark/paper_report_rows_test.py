"""The paper report's measures and rules (tests/benchmark/paper_report_rows.py) on hand-built runs whose
answers are known: what a verdict says must follow from the numbers, and a run that cannot say gives no
verdict rather than a silent zero."""

import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "benchmark"))
import paper_report_rows as rows  # noqa: E402


def make_run(ts=None, ev=None, summary=None):
    ts = {k: np.asarray(v, dtype=float) for k, v in (ts or {}).items()}
    ev = dict(ev or {})
    return {"dir": "", "summary": summary or {"status": {"code": "ok"}}, "record": None, "ts": ts,
            "n_samples": len(ts.get("time_h", [])), "ev": ev, "n_events": len(ev.get("time_h", []))}


def test_the_share_of_micro_cracks_after_a_time_counts_the_later_breaks():
    run = make_run(ts={"time_h": [0, 10, 50], "w_mean_pct": [150, 100, 40]},
                   ev={"time_h": np.array([1.0, 2.0, 30.0, 47.0]), "type": np.array(["soil-soil"] * 4)})
    assert rows.share_after_t(20.0)(run) == 0.5
    assert rows.share_after_t(46.1)(run) == 0.25


def test_the_share_after_a_time_the_run_never_reached_is_unknown_not_zero():
    run = make_run(ts={"time_h": [0, 10], "w_mean_pct": [150, 100]},
                   ev={"time_h": np.array([1.0]), "type": np.array(["soil-soil"])})
    assert math.isnan(rows.share_after_t(46.1)(run))


def test_the_last_rise_of_a_count_is_the_water_content_below_which_it_stays():
    run = make_run(ts={"time_h": [0, 1, 2, 3, 4], "w_mean_pct": [150, 130, 110, 90, 70],
                       "strip_cracks_continuum": [0, 1, 3, 3, 3]})
    assert rows.last_rise_w("strip_cracks_continuum")(run) == 110
    flat = make_run(ts={"time_h": [0, 1], "w_mean_pct": [150, 130], "strip_cracks_continuum": [0, 0]})
    assert math.isnan(rows.last_rise_w("strip_cracks_continuum")(flat))


def test_soil_soil_dominance_ends_when_the_soil_boundary_count_catches_up():
    run = make_run(ts={"time_h": [0, 2, 4, 6, 8], "w_mean_pct": [150, 140, 130, 120, 110],
                       "microcracks_soil_soil": [0, 5, 10, 12, 13], "microcracks_soil_boundary": [0, 1, 4, 12, 20]})
    assert rows.soil_soil_dominates_until_h(run) == 6
    never_led = make_run(ts={"time_h": [0, 2], "w_mean_pct": [150, 140], "microcracks_soil_soil": [0, 1],
                             "microcracks_soil_boundary": [0, 5]})
    assert rows.soil_soil_dominates_until_h(never_led) == 0.0
    led_to_the_end = make_run(ts={"time_h": [0, 2, 40], "w_mean_pct": [150, 140, 20], "microcracks_soil_soil": [0, 5, 9],
                                  "microcracks_soil_boundary": [0, 1, 2]})
    assert rows.soil_soil_dominates_until_h(led_to_the_end) == 40


def test_a_snapshot_observable_is_read_at_the_papers_water_content_only():
    snap = {"target_w_pct": 133.9, "observables": {"force_network": {"all": {"tension": {"fraction": 0.8}}}}}
    run = make_run(summary={"outputs": {"snapshots": [{"target_w_pct": None}, snap]}})
    assert rows.obs_at(133.9, "force_network.all.tension.fraction")(run) == 0.8
    assert math.isnan(rows.obs_at(100.7, "force_network.all.tension.fraction")(run))


def test_within_agrees_inside_the_tolerance_and_states_the_gap():
    verdict, gap = rows.within(124.2, 5.0, "points")([122.0, 124.0, 127.0])
    assert verdict == "agrees" and gap.startswith("+0.1 points")
    verdict, _ = rows.within(124.2, 5.0, "points")([140.0, 138.0])
    assert verdict == "disagrees"


def test_a_row_no_seed_could_produce_has_no_verdict_unless_the_paper_has_it():
    assert rows.within(3.7, 1.0, "h")([math.nan, math.nan])[0] == "–"
    assert rows.within(126.8, 5.0, "points", missing="no block")([math.nan]) == ("disagrees", "no block")
    assert rows.every_seed(lambda x: x > 0, "> 0")([math.nan])[0] == "–"


def test_every_seed_disagrees_when_one_seed_fails_the_predicate():
    verdict, gap = rows.every_seed(lambda x: x > 0.5, "> 0.5")([0.6, 0.4, 0.7])
    assert verdict == "disagrees" and gap.startswith("2 of 3")


def test_the_fitted_rows_are_exactly_the_sr1_calibration_targets():
    fitted = {r["statement"] for r in rows.ROWS if r["fitted"]}
    assert all(r["case"] == "sr1" for r in rows.ROWS if r["fitted"])
    assert len(fitted) == 4  # first soil–boundary, first soil–soil, the first line, lines at 117.6 %


def test_the_last_new_block_and_the_cutting_cracks_come_from_the_block_history():
    run = make_run(summary={"blocks": {"rises": [{"w_mean_pct": 101.4}, {"w_mean_pct": 60.0}]}, "final": {"blocks": 3}})
    assert rows.last_block_w(run) == 60.0
    assert rows.cracks_cutting_final(run) == 2.0
    assert math.isnan(rows.last_block_w(make_run(summary={"blocks": {"rises": []}})))
