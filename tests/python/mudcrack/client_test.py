"""Tests for python/mudcrack/client.py without a daemon: how submit() writes its overrides (the CLI's
--set text: dotted paths, `__` for the dot, exact numbers, true/false, comma lists), a bad path
refused before any call, a source that is neither preset, file, dict nor Case refused by type, and the
watch's idle watchdog."""
from __future__ import annotations

import threading
import time

import numpy as np
import pytest

from mudcrack import Client
from mudcrack.client import _IdleWatchdog, format_override, overrides_from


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


class FakeCall:
    def __init__(self) -> None:
        self.cancelled = threading.Event()

    def cancel(self) -> None:
        self.cancelled.set()


def test_a_watch_stream_silent_for_its_idle_time_is_cancelled_and_one_with_events_is_not() -> None:
    silent = FakeCall()
    dog = _IdleWatchdog(silent, 0.3)
    assert silent.cancelled.wait(30) and dog.fired
    busy = FakeCall()
    dog = _IdleWatchdog(busy, 2.0)
    end = time.monotonic() + 3.0
    while time.monotonic() < end:  # an event every 0.1 s keeps it open past its idle time
        dog.saw_event()
        time.sleep(0.1)
    dog.stop()
    assert not busy.cancelled.wait(3.0) and not dog.fired
