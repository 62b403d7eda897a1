#!/usr/bin/env python3
"""One demo ensemble through the local workers and through the one-node Slurm test cluster: the wall time
of the whole ensemble each way, the overhead per child, and whether every child's results are the same
bit for bit (events.csv whole; timeseries.csv without its wall_s column; summary.json without its wall
times). The issue-22 "done when" check.

  /usr/bin/python3 tests/benchmark/study_executors.py BUILD_BIN_DIR [--members 12] [--workers 2]
      [--set stop.end_w_pct=150 …] [--out DIR]

It starts the test cluster (deploy/slurm-test-cluster.sh, in OUT/slurm), a local daemon (--workers W
--cores W) and a Slurm daemon (as many children in Slurm at once as members; the cluster's node has all
the machine's CPUs, one per child), runs the two ensembles one after the other, stops everything, and
prints the figures. Exit 0 when every child matched.
"""
import argparse
import csv
import io
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCRIPT = os.path.join(ROOT, "deploy", "slurm-test-cluster.sh")


def deterministic(d):
    """A child's outputs with the wall-clock figures taken out."""
    with open(os.path.join(d, "events.csv"), "rb") as f:
        events = f.read()
    with open(os.path.join(d, "timeseries.csv"), newline="") as f:
        rows = list(csv.reader(f))
    wall = rows[0].index("wall_s") if rows and "wall_s" in rows[0] else None
    ts = [[c for k, c in enumerate(r) if k != wall] for r in rows]
    with open(os.path.join(d, "summary.json")) as f:
        summary = json.load(f)
    for k in ("wall_seconds", "stage_seconds", "output_writer_seconds", "performance"):
        summary.pop(k, None)
    return events, ts, summary


class Daemon:
    def __init__(self, bin_dir, data, flags, env):
        self.bin, self.data, self.env = bin_dir, data, env
        os.makedirs(data, exist_ok=True)
        r = subprocess.run([f"{bin_dir}/mudcrackd", "user", "add", "alice", "--data", data], capture_output=True,
                           text=True, check=True)
        self.token = r.stdout.split("\n")[0]
        self.err = open(os.path.join(data, "daemon.err"), "w")
        self.proc = subprocess.Popen([f"{bin_dir}/mudcrackd", "--listen", "127.0.0.1:0", "--data", data] + flags,
                                     stdout=subprocess.PIPE, stderr=self.err, text=True, env=env)
        line = self.proc.stdout.readline()
        m = re.search(r"\(port (\d+)\)", line)
        if not m:
            raise SystemExit(f"daemon did not start: {line}")
        self.port = int(m.group(1))

    def cli(self, *args):
        env = dict(self.env, MUDCRACK_SERVER=f"127.0.0.1:{self.port}", MUDCRACK_TOKEN=self.token)
        r = subprocess.run([f"{self.bin}/mudcrack", *args], capture_output=True, text=True, env=env)
        if r.returncode != 0:
            raise SystemExit(f"mudcrack {' '.join(args)}: {r.stderr}")
        return r.stdout

    def stop(self):
        self.proc.terminate()
        self.proc.wait(60)


def run_ensemble(d, members, sets):
    t0 = time.monotonic()
    args = ["study", "submit", "demo", "--ensemble", str(members), "--set", "threads=1", "--json"]
    for s in sets:
        args += ["--set", s]
    study = json.loads(d.cli(*args))
    while True:
        s = json.loads(d.cli("study", "show", study["id"], "--json"))
        if s["state"] in ("JOB_STATE_SUCCEEDED", "JOB_STATE_FAILED", "JOB_STATE_CANCELLED"):
            break
        time.sleep(0.5)
    wall = time.monotonic() - t0
    children = []
    for c in s["children"]:
        j = c["job"]
        d_ = os.path.join(d.data, "jobs", j["id"])
        with open(os.path.join(d_, "summary.json")) as f:
            engine_wall = json.load(f)["wall_seconds"]
        span = (int(j["end_time_ms"]) - int(j["start_time_ms"])) / 1000.0
        children.append({"id": j["id"], "label": c["label"], "dir": d_, "state": j["state"], "span_s": span,
                         "engine_s": engine_wall})
    return s, wall, children


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bin_dir")
    ap.add_argument("--members", type=int, default=12)
    ap.add_argument("--workers", type=int, default=os.cpu_count())
    ap.add_argument("--set", action="append", default=[], dest="sets")
    ap.add_argument("--out")
    a = ap.parse_args()
    a.bin_dir = os.path.abspath(a.bin_dir)
    out = a.out or tempfile.mkdtemp(prefix="study-executors-")
    os.makedirs(out, exist_ok=True)
    cluster = os.path.join(out, "slurm")
    subprocess.run(["bash", SCRIPT, "start", cluster], check=True)
    env = dict(os.environ, OMP_WAIT_POLICY="passive", SLURM_CONF=os.path.join(cluster, "slurm.conf"))
    try:
        local = Daemon(a.bin_dir, os.path.join(out, "local"), ["--workers", str(a.workers), "--cores", str(a.workers)], env)
        ls, lwall, lchildren = run_ensemble(local, a.members, a.sets)
        local.stop()
        slurm = Daemon(a.bin_dir, os.path.join(out, "slurm-data"),
                       ["--executor", "slurm", "--workers", str(a.members), "--slurm-mudcrack",
                        os.path.join(a.bin_dir, "mudcrack"), "--slurm-partitions", "debug", "--slurm-poll-s", "0.5"], env)
        ss, swall, schildren = run_ensemble(slurm, a.members, a.sets)
        slurm.stop()
    finally:
        subprocess.run(["bash", SCRIPT, "stop", cluster])
    same = 0
    for lc, sc in zip(lchildren, schildren):
        ok = lc["label"] == sc["label"] and deterministic(lc["dir"]) == deterministic(sc["dir"])
        same += ok
        print(f"  child {lc['label']:>8}: local job {lc['id']} {lc['state'][10:]}, slurm job {sc['id']} "
              f"{sc['state'][10:]}: {'identical' if ok else 'DIFFERENT'}; engine {lc['engine_s']:.2f} / "
              f"{sc['engine_s']:.2f} s, start-to-end {lc['span_s']:.2f} / {sc['span_s']:.2f} s")
    n = len(lchildren)
    lover = sum(c["span_s"] - c["engine_s"] for c in lchildren) / n
    sover = sum(c["span_s"] - c["engine_s"] for c in schildren) / n
    print(f"{n} children, {same} identical through both executors")
    print(f"ensemble wall time (submit to last child ended): local {lwall:.1f} s, Slurm {swall:.1f} s")
    smin = min(c["span_s"] - c["engine_s"] for c in schildren)
    print(f"per child, start-to-end minus the engine's own wall time: local mean {lover:.2f} s; Slurm mean "
          f"{sover:.2f} s (with the wait in Slurm's queue: all children are submitted at once), least {smin:.2f} s")
    print(f"ensemble difference per child: {(swall - lwall) / n:+.2f} s")
    print(f"outputs in {out}")
    return 0 if same == n and n == a.members else 1


if __name__ == "__main__":
    sys.exit(main())
