"""Client: mudcrackd's SimulationService for Python, over the same RPCs as the `mudcrack` CLI
(client_cli/remote_*.cpp) — bearer-token metadata, TLS when a CA file or ``tls = true`` is configured,
an idempotency key on submit (retried while the daemon is unreachable), a watch that reconnects with
resume_after_seq, results as pandas DataFrames, artefacts streamed to files by DownloadArtefact, and
studies (ensembles, sweeps, calibrations: submit, get, list, cancel, results, a polling watch)."""
from __future__ import annotations

import json
import numbers
import os
import queue
import secrets
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath
from typing import TYPE_CHECKING, Any, Dict, Iterable, Iterator, List, Mapping, Optional, Sequence, Union

import grpc

from mudcrack.errors import (DeadlineExceededError, InvalidArgumentError, MudcrackError, NotFoundError,
                             UnavailableError, from_rpc_error)
from mudcrack.jobs import Artefact, Job, JobState
from mudcrack.messages import frame, message_dict
from mudcrack.settings import Settings, resolve_settings
from mudcrack.studies import (CalibrationSource, Study, StudyResults, SweepValues, inlined_calibration_spec,
                               sweep_values)
from mudcrack.stubs import calibration_pb2, case_pb2, results_pb2, service_grpc, service_pb2, study_pb2

if TYPE_CHECKING:
    import pandas as pd

JobRef = Union[Job, str, int]
"""A job, or its id ("42" or 42)."""

Source = Union[str, os.PathLike, Mapping[str, Any], Any]
"""A preset name ("demo"), a case file's path, a case as a dict (its JSON form), or a mudcrack.v1.Case."""

_RECONNECT_TRIES = 60  # a watch retries for about a minute while the daemon is unreachable, as the CLI does


StudyRef = Union[Study, str, int]
"""A study, or its id ("3" or 3)."""


def _job_id(job: JobRef) -> str:
    return job.id if isinstance(job, Job) else str(job)


def _study_id(study: StudyRef) -> str:
    return study.id if isinstance(study, Study) else str(study)


def format_value(v: Any) -> str:
    """One value as ``--set`` reads it: booleans as true/false, numbers exactly (repr), anything else as its str."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, numbers.Integral):
        return str(int(v))
    if isinstance(v, numbers.Real):
        return repr(float(v))
    return str(v)


def format_override(path: str, value: Any) -> str:
    """One ``--set`` override, "dotted.path=value": values as format_value writes them, sequences
    comma-separated (``output.snapshot_w_pct=100,60``)."""
    if not path or "=" in path:
        raise ValueError(f"override path {path!r}: must be a non-empty field path without '=' (e.g. stop.end_time_h)")
    if isinstance(value, (list, tuple)):
        return f"{path}={','.join(format_value(v) for v in value)}"
    return f"{path}={format_value(value)}"


def overrides_from(sets: Optional[Mapping[str, Any]], kwargs: Mapping[str, Any]) -> List[str]:
    """The overrides of submit(): `sets` by exact field path, then keyword arguments, where a double
    underscore stands for the dot (``stop__end_time_h=2`` is ``stop.end_time_h=2``) and a key that
    already holds dots (``**{"stop.end_time_h": 2}``) is taken as it is."""
    out = [format_override(str(k), v) for k, v in (sets or {}).items()]
    out += [format_override(k.replace("__", "."), v) for k, v in kwargs.items()]
    return out


def _set_source(req: Any, source: "Source", what: str) -> str:
    """Sets the case of `req` (a SubmitJobRequest or SubmitStudyRequest: its case, case_json or preset)
    from `source` and returns its label (the preset, or the case file's stem)."""
    label = ""
    if isinstance(source, case_pb2.Case):
        req.case.CopyFrom(source)
        label = source.preset
    elif isinstance(source, Mapping):
        req.case_json = json.dumps(source).encode("utf-8")
        label = str(source.get("preset", ""))
    elif isinstance(source, (str, os.PathLike)):
        text = os.fspath(source)
        looks_like_file = isinstance(source, os.PathLike) or "/" in text or text.endswith(".json")
        if os.path.isfile(text):
            req.case_json = Path(text).read_bytes()
        elif looks_like_file:
            raise FileNotFoundError(f"no case file {text} (give a case file or a preset name; "
                                    "`mudcrack presets` lists them)")
        else:
            req.preset = text
        label = Path(text).stem
    else:
        raise TypeError(f"{what}: source must be a preset name, a case file path, a dict or a mudcrack.v1.Case "
                        f"(got {type(source).__name__})")
    return label


_END = object()  # the end of a stream, as queued by _pump


def _pump(call: Any, events: "queue.Queue[Any]") -> None:
    """Reads a stream into `events` (each message, then _END or the RpcError that ended it), so that
    the reader of the queue can give up on a stream that hangs."""
    try:
        for message in call:
            events.put(message)
        events.put(_END)
    except grpc.RpcError as e:
        events.put(e)


@dataclass
class Results:
    """A job's results as the store has them (GetResults): DataFrames of the time series (one row per
    sample, columns as results.proto's TimeSeriesPoint: time_h, w_mean_pct, w_top_pct, w_bottom_pct,
    microcracks_soil_soil, …), of the bond breaks (micro-cracks: index, time_h, type "soil_soil" |
    "soil_boundary", mode "tensile" | "shear" | "mixed", w_pct, x_mm, …) and of the job's log; the crack
    statistics, crack history and summary (None until the job finished after running) as dicts."""

    job: Job
    series: "pd.DataFrame"
    breaks: "pd.DataFrame"            # at most max_breaks rows; breaks_total says how many
    breaks_total: int
    cracks: Dict[str, Any]
    crack_history: Dict[str, Any]
    log: "pd.DataFrame"               # time_ms, kind, message
    artefacts: List[Artefact]
    summary: Optional[Dict[str, Any]]
    raw: Any = field(repr=False, default=None)


class Client:
    """A connection to mudcrackd as one user.

    ``Client()`` finds the server and token as the CLI does: the arguments (non-empty ones), else
    MUDCRACK_SERVER / MUDCRACK_TOKEN / MUDCRACK_CA_CERT, else ~/.config/mudcrack/config (lines
    ``server = HOST:PORT``, ``token = ...``, ``ca_cert = FILE``, ``tls = true``), else 127.0.0.1:7878.
    Failed calls raise the MudcrackError subclass of their gRPC status (NotFoundError,
    AuthenticationError, InvalidArgumentError, …) with the server's message. Usable as a context
    manager (closes the channel).
    """

    def __init__(self, server: Optional[str] = None, token: Optional[str] = None, *,
                 ca_cert: Optional[str] = None, timeout: float = 30.0,
                 settings: Optional[Settings] = None) -> None:
        self.settings = settings if settings is not None else resolve_settings(server, token, ca_cert)
        self.timeout = timeout
        self._roots: Optional[bytes] = None
        if self.settings.ca_cert:
            try:
                self._roots = Path(self.settings.ca_cert).read_bytes()
            except OSError as e:
                raise InvalidArgumentError(f"cannot read the CA certificate {self.settings.ca_cert}: {e.strerror}") from e
        self._connect()

    def _connect(self) -> None:
        """A new channel (and stub) to the server; the old one, if any, is left to the garbage collector."""
        options = [("grpc.max_receive_message_length", 64 << 20),
                   ("grpc.keepalive_time_ms", 30000), ("grpc.keepalive_timeout_ms", 10000)]
        if self.settings.tls:
            creds = grpc.ssl_channel_credentials(root_certificates=self._roots)
            self._channel = grpc.secure_channel(self.settings.server, creds, options=options)
        else:
            self._channel = grpc.insecure_channel(self.settings.server, options=options)
        self._stub = service_grpc.SimulationServiceStub(self._channel)

    def __repr__(self) -> str:
        return f"Client(server={self.settings.server!r}, tls={self.settings.tls})"

    def close(self) -> None:
        """Closes the channel; calls after this fail."""
        self._channel.close()

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    # --- plumbing ---------------------------------------------------------------------------------

    def _metadata(self) -> List[tuple]:
        return [("authorization", "Bearer " + self.settings.token)] if self.settings.token else []

    def _error(self, e: grpc.RpcError, what: str) -> MudcrackError:
        return from_rpc_error(e, what, self.settings.server, bool(self.settings.token))

    def _call(self, what: str, method: Any, request: Any, timeout: Optional[float] = None) -> Any:
        try:
            return method(request, metadata=self._metadata(), timeout=timeout or self.timeout)
        except grpc.RpcError as e:
            raise self._error(e, what) from None

    def _call_retrying(self, what: str, method: Any, request: Any) -> Any:
        """A submit: retried twice while the daemon is unreachable, with the same request id, so that a
        lost reply never queues a second job or study."""
        for attempt in range(3):
            try:
                return method(request, metadata=self._metadata(), timeout=self.timeout)
            except grpc.RpcError as e:
                retry = e.code() in (grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.DEADLINE_EXCEEDED)
                if not retry or attempt == 2:
                    raise self._error(e, what) from None
                time.sleep(1 << attempt)  # the same request id: never a second one
        raise AssertionError("unreachable")

    # --- the service ------------------------------------------------------------------------------

    def server_info(self) -> Dict[str, Any]:
        """The daemon's version, capacity, limits and the caller's identity (user, admin) as a dict."""
        return message_dict(self._call("server info", self._stub.GetServerInfo, service_pb2.GetServerInfoRequest()))

    def submit(self, source: Source, sets: Optional[Mapping[str, Any]] = None, *, name: Optional[str] = None,
               priority: int = 0, request_id: Optional[str] = None, **overrides: Any) -> Job:
        """Queues a case and returns its Job (durable once this returns).

        `source` is a preset name ("demo"), the path of a case file (protobuf JSON of mudcrack.v1.Case,
        sent as it is on disk), a dict of that JSON, or a Case message. Field overrides, as the CLI's
        ``--set``: `sets` maps field paths to values (``{"stop.end_time_h": 0.1, "bond.softening_um.y[2]": 40}``)
        and keyword arguments add more, ``__`` standing for the dot (``stop__end_time_h=0.1``). `name`
        labels the job (default: the preset or the file's stem); `priority` (−10 … 10) orders one's own
        queued jobs; `request_id` is the idempotency key (default: a random one, so a retry after a lost
        reply returns the first job instead of queueing a second).
        """
        req = service_pb2.SubmitJobRequest()
        label = _set_source(req, source, "submit")
        req.overrides.extend(overrides_from(sets, overrides))
        req.name = label if name is None else name
        req.priority = priority
        req.request_id = request_id or "py-" + secrets.token_hex(8)
        return Job.from_proto(self._call_retrying(f"submit {label or 'case'}", self._stub.SubmitJob, req))

    def job(self, job: JobRef) -> Job:
        """The job as it is now (NotFoundError for no such job, or another user's)."""
        return Job.from_proto(self._call(f"job {_job_id(job)}", self._stub.GetJob,
                                         service_pb2.GetJobRequest(job_id=_job_id(job))))

    def jobs(self, states: Optional[Iterable[Union[JobState, str]]] = None, *, owner: str = "",
             all_users: bool = False, limit: int = 50) -> List[Job]:
        """Jobs, newest first: one's own (an admin's ``all_users=True`` or ``owner=`` sees others'),
        only those in `states` when given (JobState or names like "running"), at most `limit`."""
        if limit < 1:
            raise ValueError(f"limit: must be ≥ 1 (got {limit})")
        req = service_pb2.ListJobsRequest(owner=owner, all_users=all_users)
        req.states.extend(int(JobState.parse(s)) for s in (states or []))
        out: List[Job] = []
        while True:
            req.page_size = min(500, limit - len(out))
            page = self._call("jobs", self._stub.ListJobs, req)
            out.extend(Job.from_proto(j) for j in page.jobs)
            if not page.next_page_token or len(out) >= limit:
                return out
            req.page_token = page.next_page_token

    def cancel(self, job: JobRef) -> Job:
        """Cancels a queued or running job and returns it as it is then (a running one stops within
        seconds; FailedPreconditionError for a finished one)."""
        return Job.from_proto(self._call(f"cancel {_job_id(job)}", self._stub.CancelJob,
                                         service_pb2.CancelJobRequest(job_id=_job_id(job))))

    def watch(self, job: JobRef, *, timeout: Optional[float] = None, idle_s: float = 30.0) -> Iterator[Job]:
        """Yields the job at each event — its latest state first, then every new sample and state
        change — and ends after it reaches a final state (SUCCEEDED, FAILED, CANCELLED). Breaking out
        of the loop ends the watch, never the job. While the daemon is unreachable it reconnects for
        about a minute, resuming after the last event; a stream silent for `idle_s` seconds is
        reopened the same way (after a daemon restart a stream was seen to hang without an error);
        `timeout` [s] bounds the whole watch (DeadlineExceededError)."""
        job_id = _job_id(job)
        deadline = None if timeout is None else time.monotonic() + timeout
        seq = 0
        tries = 0
        while True:
            remaining = None if deadline is None else deadline - time.monotonic()
            if remaining is not None and remaining <= 0:
                raise DeadlineExceededError(f"watch {job_id}: not final after {timeout} s", grpc.StatusCode.DEADLINE_EXCEEDED)
            call = self._stub.WatchJob(service_pb2.WatchJobRequest(job_id=job_id, resume_after_seq=seq),
                                       metadata=self._metadata(), timeout=remaining)
            events: "queue.Queue[Any]" = queue.Queue()
            reader = threading.Thread(target=_pump, args=(call, events), name="mudcrack-watch", daemon=True)
            reader.start()
            lost = "stream ended"
            idle = False
            last = time.monotonic()
            try:
                while True:
                    try:
                        item = events.get(timeout=min(1.0, idle_s))
                    except queue.Empty:
                        if time.monotonic() - last > idle_s:
                            idle = True
                            break
                        continue
                    if item is _END:
                        break
                    if isinstance(item, grpc.RpcError):
                        # a daemon stopping (SIGTERM) cancels its open streams: CANCELLED here is the
                        # server's doing (the job's own cancel is a JobEvent), so it is lost like UNAVAILABLE
                        if item.code() not in (grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.CANCELLED):
                            raise self._error(item, f"watch {job_id}") from None
                        lost = item.details() or item.code().name
                        break
                    last = time.monotonic()
                    tries = 0
                    seq = item.seq
                    current = Job.from_proto(item.job)
                    yield current
                    if current.state.final:
                        return
            finally:
                call.cancel()
            if idle:
                # a silent stream is reopened at once (a queued job may be silent for hours); one that a
                # cancel does not end is wedged, with its channel: the next stream gets a new channel
                reader.join(5.0)
                if reader.is_alive():
                    self._connect()
                continue
            tries += 1
            if tries > _RECONNECT_TRIES:
                raise UnavailableError(f"watch {job_id}: lost mudcrackd at {self.settings.server} ({lost})",
                                       grpc.StatusCode.UNAVAILABLE)
            time.sleep(1.0)

    def wait(self, job: JobRef, *, timeout: Optional[float] = None) -> Job:
        """Follows the job to its final state and returns it (see watch)."""
        last: Optional[Job] = None
        for last in self.watch(job, timeout=timeout):
            pass
        assert last is not None
        return last

    def results(self, job: JobRef, *, max_points: int = 0, max_breaks: int = 0) -> Results:
        """The job's results so far (while it runs, too): time series (evenly thinned to at most
        `max_points` rows, the last kept; 0: all), the first `max_breaks` bond breaks (0: 1000, at most
        100000), crack statistics and history, log, artefact list and, once finished, the summary."""
        if max_points < 0 or max_breaks < 0:
            raise ValueError(f"max_points and max_breaks: must be ≥ 0 (got {max_points}, {max_breaks})")
        r = self._call(f"results {_job_id(job)}", self._stub.GetResults,
                       service_pb2.GetResultsRequest(job_id=_job_id(job), max_points=max_points, max_breaks=max_breaks),
                       timeout=max(self.timeout, 120.0))
        return Results(job=Job.from_proto(r.job),
                       series=frame(r.series, results_pb2.TimeSeriesPoint.DESCRIPTOR),
                       breaks=frame(r.breaks, results_pb2.BreakEvent.DESCRIPTOR),
                       breaks_total=r.breaks_total,
                       cracks=message_dict(r.cracks),
                       crack_history=message_dict(r.crack_history),
                       log=frame(r.log, results_pb2.JobLogEntry.DESCRIPTOR),
                       artefacts=[Artefact.from_proto(a) for a in r.artefacts],
                       summary=message_dict(r.summary) if r.HasField("summary") else None,
                       raw=r)

    def time_series(self, job: JobRef, *, max_points: int = 0) -> "pd.DataFrame":
        """The job's time series as a pandas DataFrame (one row per sample; see Results)."""
        return self.results(job, max_points=max_points, max_breaks=1).series

    def breaks(self, job: JobRef, *, max_breaks: int = 0) -> "pd.DataFrame":
        """The job's bond-break events (micro-cracks) as a pandas DataFrame (see Results)."""
        return self.results(job, max_points=1, max_breaks=max_breaks).breaks

    def artefacts(self, job: JobRef) -> List[Artefact]:
        """The files in the job's directory (result.h5, result.xmf, crack maps, events.csv, summary.json, …)."""
        resp = self._call(f"artefacts {_job_id(job)}", self._stub.ListArtefacts,
                          service_pb2.ListArtefactsRequest(job_id=_job_id(job)))
        return [Artefact.from_proto(a) for a in resp.artefacts]

    def download(self, job: JobRef, dest: Union[str, os.PathLike, None] = None,
                 names: Optional[Sequence[str]] = None) -> List[Path]:
        """Streams the job's artefacts (all, or only `names`) into directory `dest` (default
        ./job-<id>), each written to NAME.part and renamed once complete; returns the files' paths.
        NotFoundError names an artefact the job does not have."""
        job_id = _job_id(job)
        wanted = self.artefacts(job_id)
        if names is not None:
            have = {a.name for a in wanted}
            for n in names:
                if n not in have:
                    raise NotFoundError(f"download {job_id}: job {job_id} has no artefact {n!r}", grpc.StatusCode.NOT_FOUND)
            wanted = [a for a in wanted if a.name in set(names)]
        out = Path(dest) if dest is not None else Path(f"job-{job_id}")
        out.mkdir(parents=True, exist_ok=True)
        written: List[Path] = []
        for a in wanted:
            written.append(self._download_one(job_id, a.name, out))
        return written

    def _download_one(self, job_id: str, name: str, out: Path) -> Path:
        parts = PurePosixPath(name).parts
        if not name or name.startswith("/") or "\\" in name or any(p in ("", ".", "..") for p in name.split("/")):
            raise MudcrackError(f"download {job_id}: refusing unsafe artefact name {name!r}")
        target = out.joinpath(*parts)
        target.parent.mkdir(parents=True, exist_ok=True)
        part = target.with_name(target.name + ".part")
        got, expect = 0, -1
        call = self._stub.DownloadArtefact(service_pb2.DownloadArtefactRequest(job_id=job_id, name=name),
                                           metadata=self._metadata())
        try:
            with open(part, "wb") as f:
                for chunk in call:
                    if chunk.offset != got:
                        raise MudcrackError(f"download {job_id}: {name}: chunk out of order "
                                            f"(at byte {chunk.offset}, expected {got})")
                    f.write(chunk.data)
                    got += len(chunk.data)
                    expect = chunk.total_bytes
            if expect >= 0 and got != expect:
                raise MudcrackError(f"download {job_id}: {name}: got {got} of {expect} bytes")
        except grpc.RpcError as e:
            part.unlink(missing_ok=True)
            raise self._error(e, f"download {job_id} {name}") from None
        except BaseException:
            call.cancel()
            part.unlink(missing_ok=True)
            raise
        os.replace(part, target)
        return target

    # --- studies ----------------------------------------------------------------------------------

    def submit_study(self, source: Optional[Source] = None, sets: Optional[Mapping[str, Any]] = None, *,
                     ensemble: Optional[int] = None, first_seed: Optional[int] = None,
                     sweep: Optional[Mapping[str, SweepValues]] = None,
                     calibration: Optional[CalibrationSource] = None, name: Optional[str] = None,
                     priority: int = 0, request_id: Optional[str] = None,
                     slurm: Optional[Mapping[str, Any]] = None, **overrides: Any) -> Study:
        """Submits a study — one parent whose children are jobs of yours — and returns it with its
        children (a calibration's come as its optimiser proposes points). Give exactly one plan:

        - ``ensemble=N``: the base case at N packing seeds, `first_seed` (default: the case's seed) onwards;
        - ``sweep={"hydraulics.n": [1.5, 2, 2.5], "seed": [1, 2]}``: every combination (a grid, the
          first field slowest; values as ``--set`` writes them, or the CLI's ``"1.5,2,2.5"``);
        - ``calibration=SPEC``: a `mudcrack calibrate` spec — its file's path (each experiment's
          ``case_file`` is inlined, as the CLI does), a dict of its JSON, or a mudcrack.v1.Calibration;
          it names its own cases, so give no `source` or overrides.

        `source` and the overrides (`sets`, keyword arguments with ``__`` for the dot) are the base
        case, as for submit(). `name` labels the study (children are "<name> #k"; default: the preset
        or the file's stem; a calibration's spec name); `priority` is every child's; `request_id` the
        idempotency key (a random one by default; retried while the daemon is unreachable); `slurm`
        narrows the daemon's Slurm settings (keys partition, account, time_limit_min, cores_per_run).
        A bad plan or case raises InvalidArgumentError naming the field (``ensemble.members``,
        ``sweep.axes[0].field``, ``calibration.targets[1].tolerance``, …); a study over the queue
        quota QuotaExceededError (refused whole).
        """
        plans = [p for p, given in (("ensemble", ensemble is not None), ("sweep", sweep is not None),
                                    ("calibration", calibration is not None)) if given]
        if len(plans) != 1:
            raise ValueError("submit_study: give exactly one of ensemble=N, sweep={field: values} or "
                             f"calibration=SPEC (got {', '.join(plans) or 'none'})")
        if first_seed is not None and ensemble is None:
            raise ValueError("submit_study: first_seed goes with ensemble=N")
        req = study_pb2.SubmitStudyRequest()
        label = ""
        if calibration is not None:
            if source is not None or sets or overrides:
                raise ValueError("submit_study: a calibration's experiments name their cases and overrides; "
                                 "give no source or overrides with calibration=")
            if isinstance(calibration, calibration_pb2.Calibration):
                req.calibration.spec.CopyFrom(calibration)
            elif isinstance(calibration, Mapping):
                req.calibration.spec_json = json.dumps(calibration)
            elif isinstance(calibration, (str, os.PathLike)):
                req.calibration.spec_json = inlined_calibration_spec(calibration)
            else:
                raise TypeError("submit_study: calibration must be a spec file's path, a dict or a "
                                f"mudcrack.v1.Calibration (got {type(calibration).__name__})")
        else:
            if source is None:
                raise ValueError("submit_study: a base case is required (a preset name, a case file, a dict "
                                 "or a Case), e.g. submit_study('demo', ensemble=4)")
            label = _set_source(req, source, "submit_study")
            req.overrides.extend(overrides_from(sets, overrides))
            if ensemble is not None:
                req.ensemble.members = ensemble
                if first_seed is not None:
                    req.ensemble.first_seed = first_seed
            else:
                assert sweep is not None
                if not sweep:
                    raise ValueError("submit_study: sweep needs at least one field, e.g. {'hydraulics.n': [1.5, 2]}")
                for path, values in sweep.items():
                    req.sweep.axes.add(field=str(path), values=sweep_values(str(path), values, format_value))
        req.name = label if name is None else name
        req.priority = priority
        req.request_id = request_id or "py-" + secrets.token_hex(8)
        allowed = {"partition", "account", "time_limit_min", "cores_per_run"}
        for key, value in (slurm or {}).items():
            if key not in allowed:
                raise ValueError(f"submit_study: slurm[{key!r}]: one of {', '.join(sorted(allowed))}")
            setattr(req.slurm, key, value)
        return Study.from_proto(self._call_retrying(f"study submit {label or plans[0]}", self._stub.SubmitStudy, req))

    def study(self, study: StudyRef) -> Study:
        """The study as it is now, with its children's jobs (NotFoundError for no such study, or another user's)."""
        return Study.from_proto(self._call(f"study {_study_id(study)}", self._stub.GetStudy,
                                           study_pb2.GetStudyRequest(study_id=_study_id(study))))

    def studies(self, *, all_users: bool = False, limit: int = 50) -> List[Study]:
        """Studies, newest first, without their children: one's own (an admin's ``all_users=True``:
        everyone's), at most `limit` (1 … 500)."""
        if not 1 <= limit <= 500:
            raise ValueError(f"limit: must be in 1 … 500 (got {limit})")
        r = self._call("studies", self._stub.ListStudies, study_pb2.ListStudiesRequest(all_users=all_users, page_size=limit))
        return [Study.from_proto(s) for s in r.studies]

    def cancel_study(self, study: StudyRef) -> Study:
        """Cancels every child that has not ended (and a calibration's optimiser) and returns the study
        then (FailedPreconditionError when all had ended)."""
        return Study.from_proto(self._call(f"study cancel {_study_id(study)}", self._stub.CancelStudy,
                                           study_pb2.CancelStudyRequest(study_id=_study_id(study))))

    def study_results(self, study: StudyRef) -> StudyResults:
        """The study's results so far (while it runs, too): the per-child table and per-metric
        statistics as DataFrames, the CSV (``save_csv(path)`` writes it) and a calibration's fit."""
        return StudyResults.from_proto(self._call(f"study results {_study_id(study)}", self._stub.GetStudyResults,
                                                  study_pb2.GetStudyResultsRequest(study_id=_study_id(study)),
                                                  timeout=max(self.timeout, 120.0)))

    def watch_study(self, study: StudyRef, *, timeout: Optional[float] = None, poll_s: float = 2.0) -> Iterator[Study]:
        """Yields the study now, then again whenever its state, children's counts or calibration
        progress change (polled every `poll_s` seconds, as `mudcrack study show --watch` does), and
        ends after a final state. Each child is a job: watch() streams its progress. `timeout` [s]
        bounds the whole watch (DeadlineExceededError)."""
        if poll_s <= 0:
            raise ValueError(f"poll_s: must be > 0 (got {poll_s})")
        study_id = _study_id(study)
        deadline = None if timeout is None else time.monotonic() + timeout
        last: Optional[tuple] = None
        while True:
            s = self.study(study_id)
            key = (s.state, s.children_total, s.children_queued, s.children_running, s.children_succeeded,
                   s.children_failed, s.children_cancelled, s.calibration)
            if key != last:
                last = key
                yield s
            if s.state.final:
                return
            if deadline is not None and time.monotonic() + poll_s > deadline:
                raise DeadlineExceededError(f"watch study {study_id}: not final after {timeout} s",
                                            grpc.StatusCode.DEADLINE_EXCEEDED)
            time.sleep(poll_s)

    def wait_study(self, study: StudyRef, *, timeout: Optional[float] = None, poll_s: float = 2.0) -> Study:
        """Follows the study to its final state and returns it (see watch_study)."""
        last: Optional[Study] = None
        for last in self.watch_study(study, timeout=timeout, poll_s=poll_s):
            pass
        assert last is not None
        return last
