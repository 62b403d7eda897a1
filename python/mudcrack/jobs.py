"""The client's view of a job (mudcrack.v1.Job, job.proto) in Python's terms: a JobState enum,
Progress and Job dataclasses with datetimes and None for "unknown", and an artefact's name and size.
Each keeps the message it came from as ``raw``."""
from __future__ import annotations

import enum
from dataclasses import dataclass, field
from datetime import datetime, timezone
from typing import Any, Optional

from mudcrack.messages import message_dict


class JobState(enum.IntEnum):
    """A job's lifecycle: QUEUED → RUNNING → SUCCEEDED | FAILED | CANCELLED (mudcrack.v1.JobState)."""

    UNSPECIFIED = 0
    QUEUED = 1
    RUNNING = 2
    SUCCEEDED = 3
    FAILED = 4
    CANCELLED = 5

    @property
    def final(self) -> bool:
        """True for SUCCEEDED, FAILED and CANCELLED: the job will not change again."""
        return self in (JobState.SUCCEEDED, JobState.FAILED, JobState.CANCELLED)

    @classmethod
    def parse(cls, value: "JobState | str | int") -> "JobState":
        """A state from a JobState, its number, or its name in any case ("running", "JOB_STATE_RUNNING")."""
        if isinstance(value, JobState):
            return value
        if isinstance(value, int):
            return cls(value)
        name = str(value).upper().removeprefix("JOB_STATE_")
        try:
            return cls[name]
        except KeyError:
            allowed = ", ".join(s.name for s in cls if s is not JobState.UNSPECIFIED)
            raise ValueError(f"unknown job state {value!r} (one of {allowed})") from None


def _time(ms: int) -> Optional[datetime]:
    return datetime.fromtimestamp(ms / 1000.0, tz=timezone.utc) if ms > 0 else None


@dataclass
class Progress:
    """The latest time-series sample of a job (mudcrack.v1.Progress), in the lab's units."""

    fraction: float = 0.0                 # of the run done [0, 1]
    time_h: float = 0.0                   # physical time reached [h]
    w_mean_pct: float = 0.0               # mean gravimetric water content [%]
    microcracks_soil_soil: int = 0        # broken soil–soil bonds [count]
    microcracks_soil_boundary: int = 0    # broken soil–mould bonds [count]
    blocks: int = 0                       # connected soil blocks [count]
    crack_intensity: float = 0.0          # CIF [-]
    eta_s: Optional[float] = None         # estimated wall time left [s] (None: unknown)
    wall_s: float = 0.0                   # engine wall time so far [s]
    max_blocks: int = 0                   # largest block count so far [count]

    @classmethod
    def from_proto(cls, p: Any) -> "Progress":
        return cls(fraction=p.fraction, time_h=p.time_h, w_mean_pct=p.w_mean_pct,
                   microcracks_soil_soil=p.microcracks_soil_soil,
                   microcracks_soil_boundary=p.microcracks_soil_boundary, blocks=p.blocks,
                   crack_intensity=p.crack_intensity, eta_s=p.eta_s if p.eta_s >= 0 else None,
                   wall_s=p.wall_s, max_blocks=p.max_blocks)


@dataclass
class Job:
    """One job of mudcrackd (mudcrack.v1.Job). Times are UTC datetimes (None: not yet)."""

    id: str
    owner: str
    name: str
    state: JobState
    preset: str
    scene: str
    priority: int
    threads: int
    particles: int                        # in the built scene [count] (0: not built yet)
    attempts: int                         # times a worker started it [count]
    queue_position: int                   # QUEUED: 1-based position (0: unknown)
    submitted: Optional[datetime]
    started: Optional[datetime]
    ended: Optional[datetime]
    progress: Progress
    stopped_by: str                       # SUCCEEDED: the stop criterion it reached ("" while running)
    error: Optional[str]                  # why it FAILED or was CANCELLED (None otherwise)
    raw: Any = field(repr=False, compare=False, default=None)

    @classmethod
    def from_proto(cls, j: Any) -> "Job":
        error = j.error.message if j.HasField("error") and (j.error.code or j.error.message) else None
        return cls(id=j.id, owner=j.owner, name=j.name, state=JobState(j.state), preset=j.preset, scene=j.scene,
                   priority=j.priority, threads=j.threads, particles=j.particles, attempts=j.attempts,
                   queue_position=j.queue_position, submitted=_time(j.submit_time_ms),
                   started=_time(j.start_time_ms), ended=_time(j.end_time_ms),
                   progress=Progress.from_proto(j.progress), stopped_by=j.stopped_by, error=error, raw=j)

    def to_dict(self) -> dict:
        """The job as the service's message has it (enums as names), e.g. for a DataFrame row."""
        return message_dict(self.raw)


@dataclass
class Artefact:
    """A file in a job's directory (mudcrack.v1.Artefact)."""

    name: str                # path relative to the job's directory, '/'-separated
    size_bytes: int
    modified: Optional[datetime]

    @classmethod
    def from_proto(cls, a: Any) -> "Artefact":
        return cls(name=a.name, size_bytes=a.size_bytes, modified=_time(a.modify_time_ms))
