"""Tests for python/mudcrack/client.py without a daemon: how submit() writes its overrides (the CLI's
--set text: dotted paths, `__` for the dot, exact numbers, true/false, comma lists), a bad path
refused before any call, a source that is neither preset, file, dict nor Case refused by type, and a
watch reopening a stream that neither yields nor ends."""
from __future__ import annotations

import threading
import time

import numpy as np
import pytest

from mudcrack import Client, JobState
from mudcrack.client import format_override, overrides_from
from mudcrack.stubs import job_pb2


def test_overrides_are_written_as_the_clis_set_text() -> None:
    assert format_override("stop.end_time_h", 0.1) == "stop.end_time_h=0.1"
    assert format_override("seed", 7) == "seed=7"
    assert format_override("output.hdf5", False) == "output.hdf5=false"
    assert format_override("fidelity", "quick") == "fidelity=quick"
    assert format_override("output.snapshot_w_pct", [100, 60.5]) == "output.snapshot_w_pct=100,60.5"
    assert format_override("soil.w0_pct", np.float64(1) / 3) == f"soil.w0_pct={1 / 3!r}"  # every digit kept
    assert format_override("threads", np.int32(2)) == "threads=2"


def test_keyword_overrides_take_a_double_underscore_for_the_dot_after_the_sets_mapping() -> None:
    assert overrides_from({"bond.softening_um.y[2]": 40}, {"stop__end_time_h": 2, "resolution": 0.5,
                                                           "stop.end_w_pct": 140}) == [
        "bond.softening_um.y[2]=40", "stop.end_time_h=2", "resolution=0.5", "stop.end_w_pct=140"]


def test_a_path_with_an_equals_sign_or_an_odd_source_is_refused_before_any_call() -> None:
    with pytest.raises(ValueError, match="without '='"):
        format_override("stop.end_time_h=1", 2)
    client = Client("127.0.0.1:1", "unused")  # nothing listens there: no call may be made
    with pytest.raises(TypeError, match="preset name, a case file path, a dict or a mudcrack.v1.Case"):
        client.submit(42)
    with pytest.raises(ValueError, match="limit: must be ≥ 1"):
        client.jobs(limit=0)
    with pytest.raises(ValueError, match="unknown job state 'done'"):
        client.jobs(states=["done"])


class WedgedCall:
    """A stream that never yields nor ends, and that cancel() does not end either."""

    def __init__(self) -> None:
        self.release = threading.Event()

    def __iter__(self):
        self.release.wait(60)
        return iter(())

    def cancel(self) -> None:
        pass


class FinalCall:
    """A stream with one event: the job SUCCEEDED."""

    def __iter__(self):
        event = job_pb2.JobEvent(seq=7, kind=job_pb2.JobEvent.KIND_SNAPSHOT)
        event.job.id, event.job.state = "1", job_pb2.JOB_STATE_SUCCEEDED
        return iter([event])

    def cancel(self) -> None:
        pass


def test_a_watch_reopens_a_wedged_stream_on_a_new_channel() -> None:
    wedged = WedgedCall()
    calls = [wedged, FinalCall()]
    requests = []

    class FakeStub:
        def WatchJob(self, request, metadata, timeout):  # noqa: N802 - the RPC's name
            requests.append(request)
            return calls.pop(0)

    client = Client("127.0.0.1:1", "unused")
    client._stub = FakeStub()
    reconnects = []
    client._connect = lambda: reconnects.append(1)  # keep the fake stub
    try:
        t0 = time.monotonic()
        seen = list(client.watch("1", idle_s=0.5, timeout=60))
    finally:
        wedged.release.set()
    assert [j.state for j in seen] == [JobState.SUCCEEDED]
    assert reconnects == [1]  # the wedged stream's channel was replaced
    assert [r.job_id for r in requests] == ["1", "1"]
    assert time.monotonic() - t0 < 30
