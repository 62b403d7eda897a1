"""Studies of mudcrackd as Python values (mudcrack.v1.Study and GetStudyResultsResponse of study.proto):
a Study with its children's counts and child jobs, a calibration's progress and fit, and the results
table and per-metric statistics as pandas DataFrames; plus the building of a SubmitStudyRequest's plan
(an ensemble, a sweep, or a calibration spec inlined as the CLI does) without any call."""
from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any, Dict, Iterable, List, Mapping, Optional, Union

from mudcrack.jobs import Job, JobState, _time
from mudcrack.messages import message_dict

if TYPE_CHECKING:
    import pandas as pd

SweepValues = Union[str, Iterable[Any]]
"""A sweep axis's values: a sequence (``[1.5, 2, 2.5]``), or the CLI's comma list (``"1.5,2,2.5"``)."""

CalibrationSource = Union[str, os.PathLike, Mapping[str, Any], Any]
"""A `mudcrack calibrate` spec: its file's path, the spec as a dict (its JSON form), or a mudcrack.v1.Calibration."""


@dataclass
class CalibrationProgress:
    """A calibration study's progress (mudcrack.v1.CalibrationProgress), kept after each evaluation."""

    evaluations: int                  # done, replayed ones included [count]
    max_evaluations: int              # the budget's [count]
    best_evaluation: Optional[int]    # index of the best so far (None: no evaluation yet)
    best_objective: Optional[float]   # its objective (None: no evaluation yet)
    finished: bool                    # the optimiser stopped
    stop_reason: str                  # "max_evaluations", "converged", "cancelled", … ("" while running)
    error: Optional[str]              # why it failed (None: it did not)

    @classmethod
    def from_proto(cls, c: Any) -> "CalibrationProgress":
        best = c.best_evaluation >= 0
        return cls(evaluations=c.evaluations, max_evaluations=c.max_evaluations,
                   best_evaluation=c.best_evaluation if best else None,
                   best_objective=c.best_objective if best else None,
                   finished=c.finished, stop_reason=c.stop_reason, error=c.error or None)


@dataclass
class StudyChild:
    """One child run of a study: its place, what varies for it (as overrides, "seed=3") and its job."""

    index: int
    label: str
    job: Job

    @classmethod
    def from_proto(cls, c: Any) -> "StudyChild":
        return cls(index=c.index, label=c.label, job=Job.from_proto(c.job))


@dataclass
class Study:
    """A study of mudcrackd (mudcrack.v1.Study): a parent whose children are ordinary jobs of its owner.

    ``state`` is the children's (RUNNING while any runs; then SUCCEEDED, FAILED or CANCELLED; a
    calibration's once its optimiser stopped). ``children`` is empty in a listing (Client.studies)."""

    id: str
    owner: str
    name: str
    kind: str                                  # "ensemble" | "sweep" | "calibration"
    state: JobState
    submitted: Optional[datetime]
    children_total: int
    children_queued: int
    children_running: int
    children_succeeded: int
    children_failed: int
    children_cancelled: int
    cancel_requested: bool
    plan: Dict[str, Any]                       # the plan as stored (plan_json parsed: kind, members, axes, spec, …)
    slurm: Dict[str, Any]                      # the Slurm narrowing asked for (empty values: the daemon's)
    children: List[StudyChild]
    calibration: Optional[CalibrationProgress]  # kind "calibration" only
    raw: Any = field(repr=False, compare=False, default=None)

    @property
    def children_done(self) -> int:
        """Children that ended, whichever way (succeeded, failed or cancelled) [count]."""
        return self.children_succeeded + self.children_failed + self.children_cancelled

    @classmethod
    def from_proto(cls, s: Any) -> "Study":
        try:
            plan = json.loads(s.plan_json) if s.plan_json else {}
        except ValueError:
            plan = {"plan_json": s.plan_json}
        return cls(id=s.id, owner=s.owner, name=s.name, kind=s.kind, state=JobState(s.state),
                   submitted=_time(s.submit_time_ms), children_total=s.children_total,
                   children_queued=s.children_queued, children_running=s.children_running,
                   children_succeeded=s.children_succeeded, children_failed=s.children_failed,
                   children_cancelled=s.children_cancelled, cancel_requested=s.cancel_requested, plan=plan,
                   slurm=message_dict(s.slurm), children=[StudyChild.from_proto(c) for c in s.children],
                   calibration=CalibrationProgress.from_proto(s.calibration) if s.HasField("calibration") else None,
                   raw=s)

    def to_dict(self) -> dict:
        """The study as the service's message has it (enums as names)."""
        return message_dict(self.raw)


def _nan_to_none(v: float) -> Optional[float]:
    return None if math.isnan(v) else v


@dataclass
class FitTarget:
    """A calibration target at the best point (mudcrack.v1.CalibrationFitTarget); None where the
    server has NaN (no seed produced it; fewer than two seeds for ``sd``)."""

    name: str
    value: float                      # the target value
    tolerance: float
    mean: Optional[float]             # over the seeds that produced it
    sd: Optional[float]               # their sample standard deviation
    missing: int                      # seeds that could not produce it [count]
    residual: float                   # (mean − value) / tolerance, penalties included
    seeds: List[Optional[float]]      # each seed's value, in seed order

    @classmethod
    def from_proto(cls, t: Any) -> "FitTarget":
        return cls(name=t.name, value=t.value, tolerance=t.tolerance, mean=_nan_to_none(t.mean),
                   sd=_nan_to_none(t.sd), missing=t.missing, residual=t.residual,
                   seeds=[_nan_to_none(v) for v in t.seeds])


@dataclass
class CalibrationFit:
    """A calibration's best point so far (its fit once ``progress.finished``)."""

    progress: CalibrationProgress
    parameters: Dict[str, float]      # at the best point (empty: no evaluation yet)
    targets: List[FitTarget]

    @classmethod
    def from_proto(cls, f: Any) -> "CalibrationFit":
        return cls(progress=CalibrationProgress.from_proto(f.progress),
                   parameters={p.name: p.value for p in f.parameters},
                   targets=[FitTarget.from_proto(t) for t in f.targets])


@dataclass
class StudyResults:
    """A study's results (GetStudyResults), from each child's summary.json.

    ``table``: one row per child in study order — ``index``, ``job_id``, ``label``, ``state``
    ("succeeded", "failed", …), ``has_summary``, a float column per metric (``metrics``: final
    ``time_h``, ``w_mean_pct``, ``blocks``, ``cif``, micro-cracks, ``first_crack_*``,
    ``first_macro_crack_time_h`` / ``_w_mean_pct``, ``particles``, ``mechanical_steps``, ``wall_s``;
    NaN where the child has no summary or its summary lacks the figure) and ``error`` (why it failed or
    was cancelled; "" otherwise). ``stats``: indexed by metric, columns ``n``, ``mean``, ``stddev``
    (sample, n − 1), ``min``, ``max`` over the succeeded children (NaN where n is 0). ``csv``: the
    server's CSV of the same (what ``/api/v1/studies/{id}/results.csv`` downloads). ``fit``: a
    calibration's (None for other kinds)."""

    study: Study
    metrics: List[str]
    table: "pd.DataFrame"
    stats: "pd.DataFrame"
    csv: str
    fit: Optional[CalibrationFit]
    raw: Any = field(repr=False, default=None)

    def save_csv(self, path: Union[str, os.PathLike]) -> Path:
        """Writes the CSV (one row per child, then the mean, stddev, min, max and n rows) to `path`."""
        out = Path(path)
        out.write_text(self.csv, encoding="utf-8")
        return out

    @classmethod
    def from_proto(cls, r: Any) -> "StudyResults":
        import pandas as pd

        from mudcrack.stubs import job_pb2

        metrics = list(r.metrics)
        names = {v.number: v.name.removeprefix("JOB_STATE_").lower() for v in job_pb2.JobState.DESCRIPTOR.values}
        columns: Dict[str, list] = {"index": [], "job_id": [], "label": [], "state": [], "has_summary": []}
        values: List[List[float]] = [[] for _ in metrics]
        errors: List[str] = []
        for row in r.rows:
            columns["index"].append(row.index)
            columns["job_id"].append(row.job_id)
            columns["label"].append(row.label)
            columns["state"].append(names.get(row.state, str(row.state)))
            columns["has_summary"].append(row.has_summary)
            for m in range(len(metrics)):
                values[m].append(row.values[m] if row.has_summary and m < len(row.values) else math.nan)
            errors.append(row.error.message if row.HasField("error") else "")
        frame = {k: pd.Series(v, dtype="int64" if k == "index" else "bool" if k == "has_summary" else "object")
                 for k, v in columns.items()}
        for m, name in enumerate(metrics):
            frame[name] = pd.Series(values[m], dtype="float64")
        frame["error"] = pd.Series(errors, dtype="object")
        index = pd.Index([s.metric for s in r.stats], name="metric", dtype="object")
        stats = pd.DataFrame(
            {"n": pd.Series([s.n for s in r.stats], index=index, dtype="int64"),
             **{k: pd.Series([getattr(s, k) if s.n > 0 else math.nan for s in r.stats], index=index, dtype="float64")
                for k in ("mean", "stddev", "min", "max")}},
            index=index)
        return cls(study=Study.from_proto(r.study), metrics=metrics, table=pd.DataFrame(frame), stats=stats,
                   csv=r.csv, fit=CalibrationFit.from_proto(r.fit) if r.HasField("fit") else None, raw=r)


def sweep_values(field_path: str, values: SweepValues, text: Any) -> List[str]:
    """One sweep axis's values as the server takes them (each written as `--set` would, by `text`);
    a string is the CLI's comma list. ValueError names the axis of an empty one."""
    if isinstance(values, str):
        out = values.split(",")
    else:
        out = [text(v) for v in values]
    if not out or any(v == "" for v in out):
        raise ValueError(f"sweep[{field_path!r}]: at least one value, none empty (got {values!r})")
    return out


def inlined_calibration_spec(path: Union[str, os.PathLike]) -> str:
    """A calibration spec file as the daemon takes it (the JSON text): each experiment's ``case_file``
    (relative to the spec) read and inlined as ``case``, since mudcrackd reads no client file — as
    `mudcrack study submit --calibration SPEC` does. FileNotFoundError / ValueError name what is wrong."""
    spec_path = Path(path)
    try:
        spec = json.loads(spec_path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise FileNotFoundError(f"no calibration spec {spec_path}") from None
    except ValueError as e:
        raise ValueError(f"{spec_path}: not JSON ({e})") from None
    if not isinstance(spec, dict):
        raise ValueError(f"{spec_path}: not a JSON object (a `mudcrack calibrate` spec)")
    for k, e in enumerate(spec.get("experiments") or []):
        if not isinstance(e, dict) or not isinstance(e.get("case_file"), str):
            continue
        case_path = spec_path.parent / e["case_file"]
        try:
            case = json.loads(case_path.read_text(encoding="utf-8"))
        except (OSError, ValueError) as err:
            raise ValueError(f"{spec_path}: experiments[{k}].case_file: cannot read {case_path} as a case file "
                             f"({err})") from None
        if not isinstance(case, dict):
            raise ValueError(f"{spec_path}: experiments[{k}].case_file: {case_path} is not a JSON object")
        del e["case_file"]
        e["case"] = case
    return json.dumps(spec)
