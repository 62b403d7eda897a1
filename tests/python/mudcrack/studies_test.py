"""Tests for python/mudcrack/studies.py and the study calls' argument checks, without a daemon: a Study
and its results read from their messages (NaN as None or NaN, a child without a summary, statistics over
no child), a sweep's values written as --set writes them, a calibration spec's case_file inlined as the
CLI does, and a request with no plan, two plans or a stray argument refused before any call."""
from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from mudcrack import Client, JobState, Study, StudyResults
from mudcrack.client import format_value
from mudcrack.studies import inlined_calibration_spec, sweep_values
from mudcrack.stubs import study_pb2


def test_a_study_message_becomes_a_study_with_its_children_and_calibration_progress() -> None:
    m = study_pb2.Study(id="7", owner="alice", name="fit", kind="calibration", state=2, submit_time_ms=1766534400000,
                        children_total=3, children_running=1, children_succeeded=1, children_failed=1,
                        plan_json='{"kind": "calibration", "priority": 0}')
    m.children.add(index=0, label="e0 sr1 seed=1", job={"id": "41", "state": 3})
    m.calibration.evaluations = 1
    m.calibration.max_evaluations = 16
    m.calibration.best_evaluation = -1
    s = Study.from_proto(m)
    assert (s.id, s.kind, s.state, s.children_done) == ("7", "calibration", JobState.RUNNING, 2)
    assert s.submitted is not None and s.submitted.year == 2025
    assert s.plan == {"kind": "calibration", "priority": 0}
    assert [(c.index, c.label, c.job.id, c.job.state) for c in s.children] == [(0, "e0 sr1 seed=1", "41", JobState.SUCCEEDED)]
    assert s.calibration is not None
    assert (s.calibration.best_evaluation, s.calibration.best_objective, s.calibration.error) == (None, None, None)
    assert Study.from_proto(study_pb2.Study(id="8", kind="ensemble")).calibration is None


def test_results_give_nan_for_a_child_without_summary_and_statistics_over_no_child() -> None:
    r = study_pb2.GetStudyResultsResponse(metrics=["time_h", "w_mean_pct"], csv="index,job_id\n")
    r.study.id = "3"
    r.rows.add(index=0, job_id="10", label="seed=1", state=3, has_summary=True, values=[0.1, math.nan])
    bad = r.rows.add(index=1, job_id="11", label="seed=2", state=4, has_summary=False)
    bad.error.message = "engine: diverged"
    r.stats.add(metric="time_h", n=1, mean=0.1, stddev=0.0, min=0.1, max=0.1)
    r.stats.add(metric="w_mean_pct", n=0)
    res = StudyResults.from_proto(r)
    t = res.table
    assert list(t.columns) == ["index", "job_id", "label", "state", "has_summary", "time_h", "w_mean_pct", "error"]
    assert list(t["state"]) == ["succeeded", "failed"]
    assert t["time_h"].dtype == "float64" and t["time_h"][0] == 0.1 and math.isnan(t["time_h"][1])
    assert math.isnan(t["w_mean_pct"][0])
    assert list(t["error"]) == ["", "engine: diverged"]
    assert res.stats.loc["time_h", "n"] == 1 and res.stats.loc["time_h", "mean"] == 0.1
    assert res.stats.loc["w_mean_pct", "n"] == 0 and math.isnan(res.stats.loc["w_mean_pct", "stddev"])
    assert res.fit is None
    r.fit.progress.best_evaluation = 2
    r.fit.progress.best_objective = 4.5
    r.fit.parameters.add(name="k", value=1.25)
    r.fit.targets.add(name="t", value=3.7, tolerance=1.0, mean=math.nan, sd=math.nan, missing=3, residual=10.0,
                      seeds=[math.nan, 2.0])
    fit = StudyResults.from_proto(r).fit
    assert fit is not None and fit.parameters == {"k": 1.25} and fit.progress.best_objective == 4.5
    assert (fit.targets[0].mean, fit.targets[0].sd, fit.targets[0].seeds) == (None, None, [None, 2.0])


def test_sweep_values_are_written_as_set_writes_them() -> None:
    assert sweep_values("hydraulics.n", [1.5, 2, True], format_value) == ["1.5", "2", "true"]
    assert sweep_values("seed", "1,2,3", format_value) == ["1", "2", "3"]
    assert sweep_values("seed", range(2), format_value) == ["0", "1"]
    for empty in ([], "1,,2"):
        with pytest.raises(ValueError, match=r"sweep\['seed'\]: at least one value"):
            sweep_values("seed", empty, format_value)


def test_a_calibration_specs_case_files_are_inlined_relative_to_the_spec(tmp_path: Path) -> None:
    (tmp_path / "cases").mkdir()
    (tmp_path / "cases" / "strip.json").write_text(json.dumps({"preset": "demo", "stop": {"end_time_h": 0.1}}))
    spec = {"name": "c", "experiments": [{"name": "a", "case_file": "cases/strip.json", "seeds": 2},
                                         {"name": "b", "case": {"preset": "sr1"}}]}
    (tmp_path / "spec.json").write_text(json.dumps(spec))
    out = json.loads(inlined_calibration_spec(tmp_path / "spec.json"))
    assert out["experiments"][0] == {"name": "a", "seeds": 2, "case": {"preset": "demo", "stop": {"end_time_h": 0.1}}}
    assert out["experiments"][1] == spec["experiments"][1]
    spec["experiments"][0]["case_file"] = "nope.json"
    (tmp_path / "spec.json").write_text(json.dumps(spec))
    with pytest.raises(ValueError, match=r"experiments\[0\]\.case_file: cannot read"):
        inlined_calibration_spec(tmp_path / "spec.json")
    with pytest.raises(FileNotFoundError, match="no calibration spec"):
        inlined_calibration_spec(tmp_path / "missing.json")


def test_a_study_with_no_plan_two_plans_or_a_stray_argument_is_refused_before_any_call() -> None:
    client = Client("127.0.0.1:1", "unused")  # nothing listens there: no call may be made
    for kwargs, message in (({}, "exactly one of .* \\(got none\\)"),
                            ({"ensemble": 2, "sweep": {"seed": [1]}}, "got ensemble, sweep"),
                            ({"sweep": {"seed": [1]}, "first_seed": 3}, "first_seed goes with ensemble"),
                            ({"ensemble": 2, "slurm": {"queue": "x"}}, r"slurm\['queue'\]: one of account")):
        with pytest.raises(ValueError, match=message):
            client.submit_study("demo", **kwargs)
    with pytest.raises(ValueError, match="give no source or overrides"):
        client.submit_study("demo", calibration={"name": "c"})
    with pytest.raises(ValueError, match="a base case is required"):
        client.submit_study(ensemble=2)
    with pytest.raises(TypeError, match="submit_study: source must be"):
        client.submit_study(42, ensemble=2)
    with pytest.raises(ValueError, match=r"limit: must be in 1 … 500"):
        client.studies(limit=0)
