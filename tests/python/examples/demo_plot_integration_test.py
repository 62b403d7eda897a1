"""Tests for python/examples/demo_plot.py: run as a user would (server and token from the CLI's
environment variables) against a real mudcrackd, on a demo stopped at w = 140 %, it follows the job
to SUCCEEDED and writes a PNG of w(t) and the micro-cracks."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

EXAMPLE = Path(__file__).resolve().parents[3] / "python" / "examples" / "demo_plot.py"


def test_the_example_follows_a_demo_run_and_writes_its_plot(daemon, tmp_path: Path) -> None:
    png = tmp_path / "demo.png"
    env = dict(os.environ, MUDCRACK_SERVER=daemon.server, MUDCRACK_TOKEN=daemon.tokens["alice"])
    r = subprocess.run([sys.executable, str(EXAMPLE), "--out", str(png), "--set", "stop.end_w_pct=140",
                        "--set", "threads=1"], env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "SUCCEEDED" in r.stdout
    assert f"wrote {png}" in r.stdout
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20000  # two panels of curves, not an empty canvas
