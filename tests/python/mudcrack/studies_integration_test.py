"""Tests for the study calls of python/mudcrack/client.py against a real mudcrackd (conftest.py starts
it): a 2-member demo ensemble submitted, watched to its end, its results table agreeing with each child's
own summary.json and its statistics with the table; a sweep's children carrying its grid; a running
study cancelled with its children; the listing per user and another user's study not found; bad plans,
overrides and calibration specs refused with the field path in the error."""
from __future__ import annotations

import json
import math
import statistics
from pathlib import Path

import pytest

from mudcrack import (Client, FailedPreconditionError, InvalidArgumentError, JobState, NotFoundError, Study,
                      StudyResults)

# short demo runs: 0.1 h of drying has cracked the strip (its first macro-crack came at 0.05 h for seed 1)
SHORT = {"stop.end_time_h": 0.1, "output.hdf5": False, "threads": 1}
WAIT_S = 600  # generous: a loaded 2-core box; a hang is the failure these bounds catch


@pytest.fixture(scope="module")
def ensemble(alice: Client):
    """A 2-member demo ensemble of alice's, submitted and watched to its end: (submitted, every watched study)."""
    study = alice.submit_study("demo", SHORT, ensemble=2, first_seed=1, name="scatter")
    seen = list(alice.watch_study(study, timeout=WAIT_S, poll_s=0.5))
    return study, seen


def test_an_ensemble_is_submitted_with_one_child_job_per_seed(ensemble) -> None:
    study, _ = ensemble
    assert isinstance(study, Study)
    assert study.id.isdigit()
    assert (study.kind, study.owner, study.name, study.children_total) == ("ensemble", "alice", "scatter", 2)
    assert study.plan == {"kind": "ensemble", "members": 2, "first_seed": 1}
    assert [c.index for c in study.children] == [0, 1]
    assert [c.label for c in study.children] == ["seed=1", "seed=2"]
    assert [c.job.name for c in study.children] == ["scatter #0", "scatter #1"]
    assert all(c.job.owner == "alice" and c.job.preset == "demo" and c.job.threads == 1 for c in study.children)
    assert study.submitted is not None and study.calibration is None


def test_watch_study_ends_with_every_child_succeeded(ensemble, alice: Client) -> None:
    study, seen = ensemble
    final = seen[-1]
    assert final.state is JobState.SUCCEEDED
    assert (final.children_succeeded, final.children_done, final.children_failed) == (2, 2, 0)
    assert all(not s.state.final for s in seen[:-1])
    done = [s.children_done for s in seen]
    assert done == sorted(done)
    for child in final.children:
        job = alice.job(child.job.id)  # each child is an ordinary job
        assert job.state is JobState.SUCCEEDED and job.progress.time_h == pytest.approx(0.1, rel=0.05)
    assert alice.wait_study(study.id, timeout=60).state is JobState.SUCCEEDED


def test_results_agree_with_each_childs_summary_and_their_statistics(ensemble, alice: Client, daemon,
                                                                     tmp_path: Path) -> None:
    study, seen = ensemble
    r = alice.study_results(study)
    assert isinstance(r, StudyResults) and r.fit is None
    t = r.table
    assert list(t["index"]) == [0, 1] and list(t["label"]) == ["seed=1", "seed=2"]
    assert list(t["state"]) == ["succeeded", "succeeded"] and t["has_summary"].all()
    assert list(t["job_id"]) == [c.job.id for c in seen[-1].children]
    assert {"time_h", "w_mean_pct", "first_macro_crack_w_mean_pct", "wall_s"} <= set(r.metrics) <= set(t.columns)
    for _, row in t.iterrows():
        summary = json.loads((daemon.data / "jobs" / row["job_id"] / "summary.json").read_text())
        assert row["time_h"] == summary["final"]["time_h"]
        assert row["w_mean_pct"] == summary["final"]["w_mean_pct"]
        assert row["microcracks_soil_soil"] == summary["microcracks"]["soil_soil"]
        assert row["first_macro_crack_w_mean_pct"] == summary["first_macro_crack"]["w_mean_pct"]
    # two packings dry differently: the scatter is real, and the statistics are the table's
    w = list(t["w_mean_pct"])
    assert w[0] != w[1]
    s = r.stats.loc["w_mean_pct"]
    assert s["n"] == 2
    assert s["mean"] == pytest.approx(statistics.mean(w), rel=1e-12)
    assert s["stddev"] == pytest.approx(statistics.stdev(w), rel=1e-12)
    assert (s["min"], s["max"]) == (min(w), max(w))
    # the CSV: a header, a row per child, then mean, stddev, min, max, n
    lines = r.csv.splitlines()
    assert lines[0].startswith("index,job_id,label,state,time_h,")
    assert [line.split(",")[3] for line in lines[1:]] == ["SUCCEEDED", "SUCCEEDED", "mean", "stddev", "min", "max", "n"]
    assert r.save_csv(tmp_path / "s.csv").read_text() == r.csv


def test_a_sweep_runs_every_value_of_its_field(alice: Client) -> None:
    study = alice.submit_study("demo", {"output.hdf5": False, "threads": 1}, sweep={"stop.end_time_h": [0.01, 0.02]})
    assert [c.label for c in study.children] == ["stop.end_time_h=0.01", "stop.end_time_h=0.02"]
    assert study.name == "demo" and study.plan["axes"] == [{"field": "stop.end_time_h", "values": ["0.01", "0.02"]}]
    assert alice.wait_study(study, timeout=WAIT_S, poll_s=0.5).state is JobState.SUCCEEDED
    t = alice.study_results(study.id).table
    assert list(t["time_h"]) == [pytest.approx(0.01, rel=0.2), pytest.approx(0.02, rel=0.2)]


def test_cancelling_a_running_study_cancels_its_children(alice: Client) -> None:
    study = alice.submit_study("demo", ensemble=2, stop__end_time_h=100000, output__hdf5=False, threads=1)
    for s in alice.watch_study(study, timeout=WAIT_S, poll_s=0.5):
        if s.children_running > 0:
            break
    else:
        pytest.fail("the study ended before a child was seen running")
    after = alice.cancel_study(study)
    assert after.cancel_requested
    final = alice.wait_study(study, timeout=WAIT_S, poll_s=0.5)
    assert final.state is JobState.CANCELLED
    assert final.children_cancelled == 2 and final.children_succeeded == 0
    assert all(c.job.state is JobState.CANCELLED for c in final.children)
    with pytest.raises(FailedPreconditionError, match=f"study cancel {study.id}"):
        alice.cancel_study(study)
    r = alice.study_results(study)
    assert list(r.table["state"]) == ["cancelled", "cancelled"]
    assert r.stats.loc["w_mean_pct", "n"] == 0 and math.isnan(r.stats.loc["w_mean_pct", "mean"])


def test_studies_are_listed_per_user_and_anothers_is_not_found(ensemble, alice: Client, bob: Client) -> None:
    study, _ = ensemble
    listed = alice.studies()
    assert study.id in {s.id for s in listed}
    assert all(s.owner == "alice" and s.children == [] for s in listed)
    ids = [int(s.id) for s in listed]
    assert ids == sorted(ids, reverse=True)  # newest first
    assert study.id not in {s.id for s in bob.studies()}
    for call in (lambda: bob.study(study), lambda: bob.study_results(study), lambda: bob.cancel_study(study)):
        with pytest.raises(NotFoundError):
            call()
    with pytest.raises(NotFoundError):
        alice.study("999999")
    with pytest.raises(InvalidArgumentError, match="study_id"):
        alice.study("x1")


def test_bad_plans_and_overrides_are_refused_naming_the_field(alice: Client) -> None:
    cases = [
        (lambda: alice.submit_study("demo", ensemble=0), "ensemble.members"),
        (lambda: alice.submit_study("demo", sweep={"stop.end_time_h=2": [1]}), "sweep.axes[0].field"),
        (lambda: alice.submit_study("demo", ensemble=2, **{"hydraulics.n": 0.5}), "hydraulics.n"),
        (lambda: alice.submit_study(calibration={"name": "c", "experiments": [{"name": "e", "case_file": "x.json"}]}),
         "calibration.experiments[0].case_file"),
    ]
    for call, path in cases:
        with pytest.raises(InvalidArgumentError) as e:
            call()
        assert any(f == path for f, _ in e.value.violations), (path, e.value.violations)
        assert path in str(e.value)
    before = {s.id for s in alice.studies()}
    with pytest.raises(InvalidArgumentError):
        alice.submit_study("no-such-preset", ensemble=2)
    assert {s.id for s in alice.studies()} == before  # nothing was stored


def test_a_resubmit_with_the_same_request_id_returns_the_first_study(alice: Client) -> None:
    first = alice.submit_study("demo", SHORT, ensemble=1, request_id="py-study-once")
    again = alice.submit_study("demo", SHORT, ensemble=1, request_id="py-study-once")
    assert again.id == first.id
    assert [c.job.id for c in again.children] == [c.job.id for c in first.children]
    assert alice.wait_study(first, timeout=WAIT_S, poll_s=0.5).state is JobState.SUCCEEDED
