"""Tests for python/mudcrack/client.py against a real mudcrackd (conftest.py starts it): a demo run
submitted, watched to its end, its results as DataFrames that agree with the daemon's own files, its
artefacts downloaded byte for byte; a running job cancelled; a wrong or missing token, another user's
job and a bad override each raising their exception with the server's message; an idempotent
resubmit; the server and token taken from the CLI's environment variables and config file."""
from __future__ import annotations

import contextlib
import csv
import json
import socket
import threading
from pathlib import Path

import pandas as pd
import pytest

from mudcrack import (AuthenticationError, Client, FailedPreconditionError, InvalidArgumentError, JobState,
                      NotFoundError, UnavailableError)

# stopped at w = 140 % (the preset goes on to 120 %): cracked and detached already, in seconds
DEMO_STOP = {"stop.end_w_pct": 140}
WAIT_S = 300  # generous: a loaded 2-core box; a hang is the failure these bounds catch


@pytest.fixture(scope="module")
def demo_run(alice: Client):
    """A demo job of alice's, submitted and watched to its end: (the submitted job, every watched job)."""
    job = alice.submit("demo", DEMO_STOP, threads=1)
    seen = list(alice.watch(job, timeout=WAIT_S))
    return job, seen


def test_submit_returns_the_queued_demo_job_with_its_preset_scene_and_owner(demo_run) -> None:
    job, _ = demo_run
    assert job.id.isdigit()
    assert (job.preset, job.scene, job.owner, job.name) == ("demo", "drying", "alice", "demo")
    assert job.threads == 1
    assert job.submitted is not None


def test_watch_yields_rising_progress_and_ends_with_the_succeeded_job(demo_run) -> None:
    job, seen = demo_run
    assert len(seen) >= 2
    assert all(j.id == job.id for j in seen)
    assert seen[-1].state is JobState.SUCCEEDED
    assert all(not j.state.final for j in seen[:-1])
    fractions = [j.progress.fraction for j in seen]
    assert fractions == sorted(fractions)
    assert seen[-1].progress.fraction == pytest.approx(1.0)
    assert seen[-1].stopped_by == "end_w_pct"
    assert seen[-1].progress.w_mean_pct <= 140.0 + 1e-9
    assert any(j.state is JobState.RUNNING for j in seen)


def test_watching_a_finished_job_replays_its_final_state_at_once(alice: Client, demo_run) -> None:
    job, _ = demo_run
    replay = list(alice.watch(job.id, timeout=60))
    assert [j.state for j in replay] == [JobState.SUCCEEDED]
    assert alice.wait(int(job.id), timeout=60).state is JobState.SUCCEEDED


def test_results_are_dataframes_that_agree_with_the_jobs_own_files(alice: Client, daemon, demo_run) -> None:
    job, _ = demo_run
    r = alice.results(job)
    assert r.job.state is JobState.SUCCEEDED
    s = r.series
    assert isinstance(s, pd.DataFrame)
    assert len(s) >= 3
    assert {"time_h", "w_mean_pct", "w_top_pct", "w_bottom_pct", "microcracks_soil_soil",
            "microcracks_soil_boundary", "blocks", "crack_intensity"} <= set(s.columns)
    assert s["microcracks_soil_soil"].dtype == "int64" and s["w_mean_pct"].dtype == "float64"
    assert s["time_h"].is_monotonic_increasing
    assert s["w_mean_pct"].iloc[-1] < s["w_mean_pct"].iloc[0]
    assert s["microcracks_soil_soil"].is_monotonic_increasing
    # the strip cracked inside and detached from the mould; the statistics match the last sample
    assert r.cracks["soil_soil"] > 0 and r.cracks["soil_boundary"] > 0
    assert r.cracks["soil_soil"] == s["microcracks_soil_soil"].iloc[-1]
    assert r.cracks["soil_boundary"] == s["microcracks_soil_boundary"].iloc[-1]
    assert r.cracks["tensile"] + r.cracks["shear"] + r.cracks["mixed"] == r.cracks["soil_soil"] + r.cracks["soil_boundary"]
    # the break events: the first ones, typed by name, in order
    b = r.breaks
    assert r.breaks_total == r.cracks["soil_soil"] + r.cracks["soil_boundary"]
    assert len(b) == min(r.breaks_total, 1000)
    assert set(b["type"]) <= {"soil_soil", "soil_boundary"} and set(b["mode"]) <= {"tensile", "shear", "mixed"}
    assert list(b["index"]) == list(range(len(b)))
    assert b["time_h"].is_monotonic_increasing
    # the summary and crack history are the ones of the job's summary.json
    summary_file = json.loads((daemon.data / "jobs" / job.id / "summary.json").read_text())
    assert r.summary is not None and r.summary["status"] == "OK"
    assert r.summary["microcracks_soil_soil"] == r.cracks["soil_soil"]
    assert r.crack_history["first_macro_crack"] is not None
    assert r.crack_history["first_macro_crack"]["break_index"] == summary_file["first_macro_crack"]["break_index"]
    assert len(r.crack_history["rises"]) == len(summary_file["blocks"]["rises"])
    assert {"submitted", "started", "finished"} <= set(r.log["kind"])
    assert "result.h5" in {a.name for a in r.artefacts}


def test_time_series_and_breaks_thin_to_the_asked_sizes(alice: Client, demo_run) -> None:
    job, _ = demo_run
    full = alice.time_series(job)
    thin = alice.time_series(job, max_points=3)
    assert len(thin) == 3
    assert thin["time_h"].iloc[-1] == full["time_h"].iloc[-1]  # the last row is kept
    first = alice.breaks(job, max_breaks=5)
    assert len(first) == 5
    assert list(first["index"]) == [0, 1, 2, 3, 4]


def test_download_writes_the_artefacts_byte_for_byte(alice: Client, daemon, demo_run, tmp_path: Path) -> None:
    job, _ = demo_run
    files = alice.download(job, tmp_path / "dl", names=["result.h5", "summary.json"])
    assert sorted(p.name for p in files) == ["result.h5", "summary.json"]
    for p in files:
        assert p.read_bytes() == (daemon.data / "jobs" / job.id / p.name).read_bytes()
        assert p.stat().st_size > 0
    assert not list((tmp_path / "dl").glob("*.part"))
    everything = alice.download(job, tmp_path / "all")
    assert {p.relative_to(tmp_path / "all").as_posix() for p in everything} == {a.name for a in alice.artefacts(job)}
    with pytest.raises(NotFoundError, match="no artefact 'nope.txt'"):
        alice.download(job, tmp_path / "x", names=["nope.txt"])


def test_a_running_job_is_cancelled_and_cannot_be_cancelled_twice(alice: Client) -> None:
    job = alice.submit("demo", stop__end_time_h=100000, output__hdf5=False, threads=1)
    for j in alice.watch(job, timeout=WAIT_S):
        if j.state is JobState.RUNNING and j.progress.fraction > 0:
            break
    else:
        pytest.fail("the job ended before it was seen running")
    alice.cancel(job)
    final = alice.wait(job, timeout=WAIT_S)
    assert final.state is JobState.CANCELLED
    assert final.progress.fraction < 1.0
    with pytest.raises(FailedPreconditionError) as e:
        alice.cancel(job)
    assert e.value.message  # the server's reason
    assert job.id in {j.id for j in alice.jobs(states=["cancelled"])}


def test_a_wrong_or_missing_token_raises_authentication_error(daemon) -> None:
    with Client(daemon.server, "mct_not-a-token") as c:
        with pytest.raises(AuthenticationError) as e:
            c.jobs()
    assert e.value.code.name == "UNAUTHENTICATED"
    assert isinstance(e.value, PermissionError)
    with Client(daemon.server) as c:
        with pytest.raises(AuthenticationError, match="no token"):
            c.submit("demo")


def test_another_users_job_is_not_found_and_left_untouched(alice: Client, bob: Client, demo_run, tmp_path: Path) -> None:
    job, _ = demo_run
    for call in (lambda: bob.job(job), lambda: bob.results(job), lambda: bob.cancel(job),
                 lambda: bob.download(job, tmp_path / "b"), lambda: list(bob.watch(job, timeout=60))):
        with pytest.raises(NotFoundError):
            call()
    assert job.id not in {j.id for j in bob.jobs()}
    assert alice.job(job).state is JobState.SUCCEEDED
    with pytest.raises(NotFoundError):
        alice.job("999999")


def test_a_bad_override_raises_invalid_argument_naming_the_field(alice: Client) -> None:
    with pytest.raises(InvalidArgumentError) as e:
        alice.submit("demo", **{"hydraulics.n": 0.5})
    assert any(field == "hydraulics.n" for field, _ in e.value.violations), e.value.violations
    assert "hydraulics.n" in str(e.value)
    with pytest.raises(InvalidArgumentError):
        alice.submit("no-such-preset")
    with pytest.raises(FileNotFoundError, match="no case file"):
        alice.submit("missing/case.json")


def test_a_case_file_and_a_dict_are_submitted_as_the_cli_does(alice: Client, tmp_path: Path) -> None:
    case = {"preset": "demo", "stop": {"end_time_h": 0.001}, "output": {"hdf5": False}}
    path = tmp_path / "short.json"
    path.write_text(json.dumps(case))
    from_file = alice.submit(path)
    from_dict = alice.submit(case, name="from-dict")
    assert (from_file.name, from_dict.name) == ("short", "from-dict")
    for job in (from_file, from_dict):
        final = alice.wait(job, timeout=WAIT_S)
        assert final.state is JobState.SUCCEEDED, final.error
        assert final.progress.time_h == pytest.approx(0.001, rel=0.5)


def test_resubmitting_with_the_same_request_id_returns_the_first_job(alice: Client) -> None:
    first = alice.submit("demo", {"stop.end_time_h": 0.001}, request_id="py-test-idempotent")
    again = alice.submit("demo", {"stop.end_time_h": 0.001}, request_id="py-test-idempotent")
    assert again.id == first.id
    assert alice.wait(first, timeout=WAIT_S).state is JobState.SUCCEEDED


def test_jobs_lists_ones_own_newest_first_filtered_by_state_and_limited(alice: Client, bob: Client) -> None:
    first = alice.submit("demo", {"stop.end_time_h": 0.001, "output.hdf5": False}, name="list-1")
    second = alice.submit("demo", {"stop.end_time_h": 0.001, "output.hdf5": False}, name="list-2")
    assert [j.id for j in alice.jobs(limit=2)] == [second.id, first.id]
    for job in (first, second):
        alice.wait(job, timeout=WAIT_S)
    mine = alice.jobs(limit=500)
    assert [int(j.id) for j in mine] == sorted((int(j.id) for j in mine), reverse=True)
    assert {first.id, second.id} <= {j.id for j in alice.jobs(states=[JobState.SUCCEEDED, "cancelled"], limit=500)}
    assert not {first.id, second.id} & {j.id for j in alice.jobs(states=["queued", "running"], limit=500)}
    assert all(j.owner == "bob" for j in bob.jobs(limit=500))


def test_client_finds_the_server_and_token_where_the_cli_does(daemon, monkeypatch: pytest.MonkeyPatch,
                                                               tmp_path: Path) -> None:
    config = tmp_path / "config" / "mudcrack" / "config"
    config.parent.mkdir(parents=True)
    config.write_text(f"# written by the test\nserver = {daemon.server}\ntoken = \"{daemon.tokens['bob']}\"\n")
    with Client() as c:
        assert c.server_info()["user"] == "bob"
    monkeypatch.setenv("MUDCRACK_TOKEN", daemon.tokens["alice"])  # the environment wins over the file
    with Client() as c:
        info = c.server_info()
    assert info["user"] == "alice" and info["admin"] is False and info["workers"] == 2
    with Client(token=daemon.tokens["bob"]) as c:  # and an argument over the environment
        assert c.server_info()["user"] == "bob"


def test_the_break_events_are_the_rows_of_the_jobs_events_csv(alice: Client, daemon, demo_run) -> None:
    job, _ = demo_run
    with open(daemon.data / "jobs" / job.id / "events.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    b = alice.breaks(job, max_breaks=100000)
    assert len(rows) > 0 and len(b) == len(rows)
    assert list(b["bond"]) == [int(r["bond"]) for r in rows]
    assert list(b["type"]) == [r["type"].replace("-", "_") for r in rows]
    assert list(b["mode"]) == [r["mode"] for r in rows]
    assert b["time_h"].tolist() == pytest.approx([float(r["time_h"]) for r in rows], rel=1e-12)


def test_with_tls_the_client_connects_through_the_servers_certificate(tls_daemon, monkeypatch: pytest.MonkeyPatch) -> None:
    d, cert = tls_daemon
    with Client(d.server, d.tokens["alice"], ca_cert=str(cert)) as c:
        assert c.settings.tls
        assert c.server_info()["user"] == "alice"
    monkeypatch.setenv("MUDCRACK_CA_CERT", str(cert))  # the CLI's variable turns TLS on too
    with Client(d.server, d.tokens["alice"]) as c:
        assert c.jobs() == []
    monkeypatch.delenv("MUDCRACK_CA_CERT")
    with Client(d.server, d.tokens["alice"], timeout=30) as c:  # a plain-text client cannot talk to it
        with pytest.raises(UnavailableError, match=r"is mudcrackd running at 127\.0\.0\.1:"):
            c.jobs()
    with pytest.raises(InvalidArgumentError, match="cannot read the CA certificate"):
        Client(d.server, ca_cert=str(cert) + ".missing")


def test_a_watch_follows_its_job_across_a_daemon_restart(daemon_runner, tmp_path: Path) -> None:
    with socket.socket() as s:  # a fixed port, so that the restarted daemon is where the client looks
        s.bind(("127.0.0.1", 0))
        listen = f"127.0.0.1:{s.getsockname()[1]}"
    with contextlib.ExitStack() as daemons:
        d = daemons.enter_context(daemon_runner(tmp_path, listen=listen, name="first"))
        first = daemons.pop_all()
        with Client(d.server, d.tokens["alice"]) as c:
            job = c.submit("demo", {"stop.end_w_pct": 130}, threads=1)  # tens of seconds: the restart lands mid-run
            seen: list = []
            problems: list = []
            running = threading.Event()

            def follow() -> None:
                try:
                    for j in c.watch(job, timeout=WAIT_S):
                        seen.append(j)
                        if j.state is JobState.RUNNING and j.progress.fraction > 0.05:
                            running.set()
                except BaseException as e:  # noqa: BLE001 - reported below
                    problems.append(e)
                running.set()

            watcher = threading.Thread(target=follow, daemon=True)
            watcher.start()
            assert running.wait(WAIT_S), "the job was not seen running"
            first.close()  # SIGTERM: the running job checkpoints and goes back to the queue
            daemons.enter_context(daemon_runner(tmp_path, listen=listen, tokens=d.tokens, name="second"))
            watcher.join(WAIT_S)
            assert not watcher.is_alive(), f"the watch did not end; last seen: {seen[-1] if seen else None}"
            assert not problems, problems
            final = seen[-1]
            assert final.state is JobState.SUCCEEDED, final.error
            assert final.attempts == 2  # interrupted once, resumed by the second daemon
            assert c.results(job).summary["status"] == "OK"
