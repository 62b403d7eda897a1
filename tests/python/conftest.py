"""Fixtures of the Python client's tests: a real mudcrackd (MUDCRACK_BIN_DIR) on a free loopback port
with a temporary data directory and two users, alice and bob, with their bearer tokens (plain text, or
TLS with a self-signed certificate) and a Client of each; and an
environment with no MUDCRACK_* variables and an empty config directory, so that nothing of the
machine's own settings reaches a test."""
from __future__ import annotations

import contextlib
import ctypes
import os
import re
import signal
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, Iterator, Optional, Sequence, Tuple

import pytest

BIN_DIR = Path(os.environ.get("MUDCRACK_BIN_DIR", "build/bin"))


@pytest.fixture(autouse=True)
def clean_environment(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    for var in ("MUDCRACK_SERVER", "MUDCRACK_TOKEN", "MUDCRACK_CA_CERT"):
        monkeypatch.delenv(var, raising=False)
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))


@dataclass
class Daemon:
    """A running mudcrackd: its address, data directory and the users' tokens."""

    server: str
    data: Path
    tokens: Dict[str, str]
    process: subprocess.Popen
    err_path: Path

    @property
    def port(self) -> int:
        return int(self.server.rsplit(":", 1)[1])

    def stderr(self) -> str:
        return self.err_path.read_text(errors="replace")


def _stop_with_parent() -> None:
    """In the daemon's child process: SIGTERM when its parent thread dies, so that no daemon outlives an
    aborted run (the reason to start daemons from a test's main thread only)."""
    ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG


def add_user(data: Path, name: str) -> str:
    """Creates a user in the store of `data` with `mudcrackd user add` and returns their token."""
    r = subprocess.run([str(BIN_DIR / "mudcrackd"), "user", "add", name, "--data", str(data)],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    token = r.stdout.splitlines()[0]
    assert token.startswith("mct_"), r.stdout
    return token


@contextlib.contextmanager
def run_daemon(root: Path, extra: Sequence[str] = (), listen: str = "127.0.0.1:0",
               tokens: Optional[Dict[str, str]] = None, name: str = "daemon") -> Iterator[Daemon]:
    """mudcrackd on `listen` (default: a free loopback port) with 2 workers, data in `root`/data, users
    alice and bob (created unless their `tokens` are given: a restart on the same data); stopped with
    SIGTERM at the end (and it must then exit 0). Its output goes to `root`/`name`.{out,err}."""
    data = root / "data"
    if tokens is None:
        tokens = {user: add_user(data, user) for user in ("alice", "bob")}
    out_path, err_path = root / f"{name}.out", root / f"{name}.err"
    with open(out_path, "wb") as out, open(err_path, "wb") as err:
        process = subprocess.Popen([str(BIN_DIR / "mudcrackd"), "--listen", listen, "--data", str(data),
                                    "--workers", "2", "--cores", "2", *extra], stdout=out, stderr=err,
                                   preexec_fn=_stop_with_parent)
    d = Daemon("", data, tokens, process, err_path)
    try:
        # a generous wait: a loaded 2-core box may take seconds to start it
        deadline = time.monotonic() + 60
        while True:
            m = re.search(r"\(port (\d+)\)", out_path.read_text(errors="replace"))
            if m:
                d.server = f"127.0.0.1:{m.group(1)}"
                break
            assert process.poll() is None, f"mudcrackd exited with {process.returncode}: {d.stderr()}"
            assert time.monotonic() < deadline, f"mudcrackd did not listen within 60 s: {d.stderr()}"
            time.sleep(0.1)
        yield d
    finally:
        if process.poll() is None:
            process.send_signal(signal.SIGTERM)
            try:
                process.wait(timeout=60)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
                pytest.fail(f"mudcrackd did not stop within 60 s of SIGTERM: {d.stderr()}")
    assert process.returncode == 0, f"mudcrackd exited with {process.returncode}: {d.stderr()}"


@pytest.fixture(scope="module")
def daemon(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Daemon]:
    """A plain-text mudcrackd shared by a test module's tests."""
    with run_daemon(tmp_path_factory.mktemp("mudcrackd")) as d:
        yield d


def _client(d: Daemon, user: str):
    from mudcrack import Client  # here: the examples' tests import no client

    with Client(d.server, d.tokens[user]) as c:
        yield c


@pytest.fixture(scope="module")
def alice(daemon: Daemon):
    """A Client of alice's on the module's daemon."""
    yield from _client(daemon, "alice")


@pytest.fixture(scope="module")
def bob(daemon: Daemon):
    """A Client of bob's on the module's daemon."""
    yield from _client(daemon, "bob")


@pytest.fixture
def tls_daemon(tmp_path: Path) -> Iterator[Tuple[Daemon, Path]]:
    """A mudcrackd serving TLS with a self-signed certificate for 127.0.0.1 (made by openssl): (it, the certificate)."""
    key, cert = tmp_path / "server.key", tmp_path / "server.crt"
    r = subprocess.run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", str(key), "-out", str(cert),
                        "-days", "1", "-subj", "/CN=localhost", "-addext", "subjectAltName=IP:127.0.0.1,DNS:localhost"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    root = tmp_path / "tls"
    root.mkdir()
    with run_daemon(root, ["--tls-cert", str(cert), "--tls-key", str(key)]) as d:
        yield d, cert



@pytest.fixture
def daemon_runner():
    """run_daemon itself, for a test that stops and restarts daemons of its own."""
    return run_daemon
