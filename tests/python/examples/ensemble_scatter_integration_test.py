"""Tests for python/examples/ensemble_scatter.py: run as a user would (server and token from the CLI's
environment variables) against a real mudcrackd, on a 2-member demo ensemble of short runs, it follows the
study to SUCCEEDED, prints the statistics, writes the CSV the server gives and a PNG of the metric per seed."""
from __future__ import annotations

import csv
import os
import subprocess
import sys
from pathlib import Path

EXAMPLE = Path(__file__).resolve().parents[3] / "python" / "examples" / "ensemble_scatter.py"


def test_the_example_follows_an_ensemble_and_writes_its_table_and_plot(daemon, tmp_path: Path) -> None:
    png, table = tmp_path / "scatter.png", tmp_path / "scatter.csv"
    env = dict(os.environ, MUDCRACK_SERVER=daemon.server, MUDCRACK_TOKEN=daemon.tokens["alice"])
    r = subprocess.run([sys.executable, str(EXAMPLE), "--members", "2", "--out", str(png), "--csv", str(table),
                        "--set", "stop.end_time_h=0.1", "--set", "output.hdf5=false", "--set", "threads=1"],
                       env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "SUCCEEDED 2/2 done" in r.stdout
    assert "first_macro_crack_w_mean_pct" in r.stdout and f"wrote {png}" in r.stdout
    rows = list(csv.DictReader(table.open()))
    assert [row["label"] for row in rows[:2]] == ["seed=1", "seed=2"]
    assert [row["state"] for row in rows] == ["SUCCEEDED", "SUCCEEDED", "mean", "stddev", "min", "max", "n"]
    values = [float(row["first_macro_crack_w_mean_pct"]) for row in rows[:2]]
    assert float(rows[2]["first_macro_crack_w_mean_pct"]) == sum(values) / 2
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10000
    bad = subprocess.run([sys.executable, str(EXAMPLE), "--members", "1", "--metric", "nope", "--out", str(png),
                          "--set", "stop.end_time_h=0.01", "--set", "output.hdf5=false"],
                         env=env, capture_output=True, text=True, timeout=600)
    assert bad.returncode == 2 and "--metric nope: not a column" in bad.stderr
