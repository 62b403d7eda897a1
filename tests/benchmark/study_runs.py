"""Running `mudcrack run` and reading what a run wrote: the helpers shared by study.py and validate_paper.py.

A run is one `mudcrack run CASE --out DIR --threads N --set field=value ...` process. Next to the engine's
outputs (summary.json, timeseries.csv, events.csv, crack-map PNGs) this module writes `study_run.json` with
the exact command, its exit code, the process wall time and the machine's load average before and after,
so a later invocation with the same command reuses the directory instead of running again.

Readers return plain dicts of numpy arrays; the metric helpers (values at a fixed mean water content, at a
fixed time, micro-crack counts by type) are what both scripts compare against references.

Run with Debian's /usr/bin/python3 (numpy, matplotlib from python3-numpy, python3-matplotlib).
"""

import csv
import json
import math
import os
import shlex
import subprocess
import sys
import tempfile
import time

import numpy as np

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
RUN_RECORD = "study_run.json"


def find_mudcrack(explicit=None):
    """The mudcrack binary: `explicit`, else $MUDCRACK_BIN, else build/bin/mudcrack in the repository."""
    for cand in (explicit, os.environ.get("MUDCRACK_BIN"), os.path.join(REPO, "build", "bin", "mudcrack")):
        if cand:
            if os.path.isfile(cand) and os.access(cand, os.X_OK):
                return os.path.abspath(cand)
            if cand == explicit:
                sys.exit(f"error: --mudcrack {explicit}: no such executable")
    sys.exit("error: no mudcrack binary (build it: cmake --build build --target mudcrack, or pass --mudcrack PATH)")


def binary_build(binary):
    """Size and modification time of the binary: a rebuilt binary is a different engine."""
    st = os.stat(binary)
    return f"{st.st_size}-{int(st.st_mtime)}"


def git_head():
    """`git describe --always --dirty` of the repository when the run started ('' outside git)."""
    try:
        return subprocess.run(["git", "-C", REPO, "describe", "--always", "--dirty"], capture_output=True, text=True,
                              timeout=20).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""


def preset_case(binary, preset, sets=()):
    """The complete case of a preset (with overrides) as a dict, from `mudcrack preset NAME`."""
    cmd = [binary, "preset", preset]
    for s in sets:
        cmd += ["--set", s]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def get_field(case, path):
    """A dotted field of a case dict ("motion.relax_tolerance"); None when absent."""
    node = case
    for part in path.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node


def scratch_dir(*parts):
    """A directory under the system's temporary directory (where runs go unless told otherwise)."""
    return os.path.join(tempfile.gettempdir(), *parts)


def portable_command(cmd):
    """The command as reports show it, naming no machine's paths: the binary relative to the repository
    (or just `mudcrack`), the run directory as RUNS_DIR/<run>."""
    shown = []
    for k, c in enumerate(cmd):
        if k == 0:
            shown.append(os.path.relpath(c, REPO) if c.startswith(REPO + os.sep) else "mudcrack")
        elif cmd[k - 1] in ("--out", "-o"):
            shown.append("RUNS_DIR/" + os.path.basename(c.rstrip(os.sep)))
        else:
            shown.append(c)
    return " ".join(shlex.quote(c) for c in shown)


def command_for(binary, case, out_dir, sets, threads):
    cmd = [binary, "run", case, "--out", out_dir, "--quiet"]
    if threads is not None:
        cmd += ["--threads", str(threads)]
    for s in sets:
        cmd += ["--set", s]
    return cmd


def run_measured(cmd, logf, timeout_s=None):
    """Runs cmd (output to logf) and returns (exit code, its own CPU seconds): the child's rusage from
    wait4, not RUSAGE_CHILDREN, which would also count every other run this process reaped meanwhile
    (runs in parallel threads). A run past timeout_s is killed: exit code 124."""
    p = subprocess.Popen(cmd, stdout=logf, stderr=subprocess.STDOUT)
    deadline = None if timeout_s is None else time.monotonic() + timeout_s
    timed_out = False
    while True:
        pid, status, ru = os.wait4(p.pid, os.WNOHANG)
        if pid == p.pid:
            break
        if deadline is not None and time.monotonic() > deadline and not timed_out:
            p.kill()
            timed_out = True
        time.sleep(0.2)
    p.returncode = os.waitstatus_to_exitcode(status)  # reaped here: Popen must not wait for it again
    return (124 if timed_out else p.returncode), ru.ru_utime + ru.ru_stime


def run_case(binary, case, out_dir, sets=(), threads=None, timeout_s=None, rerun=False, log=print):
    """Runs one case into out_dir unless a finished run with the same command is already there.

    Returns the run record (dict): command, rc, process_wall_s, loadavg_before/after, reused."""
    out_dir = os.path.abspath(out_dir)
    cmd = command_for(binary, case, out_dir, list(sets), threads)
    rec_path = os.path.join(out_dir, RUN_RECORD)
    # the binary path is not part of the identity (the same case from another build dir is the same run),
    # but the binary's build is: a rebuilt engine runs again
    ident = cmd[1:]
    build = binary_build(binary)
    if not rerun and os.path.exists(rec_path) and os.path.exists(os.path.join(out_dir, "summary.json")):
        with open(rec_path) as f:
            rec = json.load(f)
        if rec.get("ident") == ident and rec.get("rc") == 0 and rec.get("binary_build") == build:
            rec["reused"] = True
            log(f"  reuse {out_dir}")
            return rec
    os.makedirs(out_dir, exist_ok=True)
    for name in ("summary.json", "timeseries.csv", "events.csv"):
        p = os.path.join(out_dir, name)
        if os.path.exists(p):
            os.remove(p)
    log("  $ " + " ".join(shlex.quote(c) for c in cmd))
    load0 = os.getloadavg()
    t0 = time.monotonic()
    with open(os.path.join(out_dir, "mudcrack.log"), "w") as logf:
        rc, cpu = run_measured(cmd, logf, timeout_s)
    wall = time.monotonic() - t0
    rec = {
        "ident": ident,
        "command": portable_command(cmd),
        "rc": rc,
        "process_wall_s": wall,
        "process_cpu_s": cpu,
        "loadavg_before": load0,
        "loadavg_after": os.getloadavg(),
        "cpu_count": os.cpu_count(),
        "binary_build": build,
        "git_head": git_head(),
        "finished_at": time.strftime("%Y-%m-%dT%H:%M:%S"),
        "reused": False,
    }
    with open(rec_path, "w") as f:
        json.dump(rec, f, indent=1)
    log(f"    rc={rc} wall={wall:.1f} s cpu={cpu:.1f} s load={load0[0]:.1f}->{rec['loadavg_after'][0]:.1f}")
    return rec


def _read_csv(path):
    if not os.path.exists(path):
        return {}, 0
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}, 0
    head, body = rows[0], rows[1:]
    cols = {}
    for k, name in enumerate(head):
        vals = []
        for r in body:
            v = r[k] if k < len(r) else ""
            try:
                vals.append(float(v))
            except ValueError:
                vals.append(v)
        if all(isinstance(v, float) for v in vals):
            cols[name] = np.array(vals, dtype=float)
        else:
            cols[name] = np.array(vals, dtype=object)
    return cols, len(body)


def load_run(out_dir):
    """summary (dict or None), ts (timeseries columns), ev (events columns), record, dir."""
    run = {"dir": out_dir, "summary": None, "record": None}
    p = os.path.join(out_dir, "summary.json")
    if os.path.exists(p):
        with open(p) as f:
            run["summary"] = json.load(f)
    p = os.path.join(out_dir, RUN_RECORD)
    if os.path.exists(p):
        with open(p) as f:
            run["record"] = json.load(f)
    run["ts"], run["n_samples"] = _read_csv(os.path.join(out_dir, "timeseries.csv"))
    run["ev"], run["n_events"] = _read_csv(os.path.join(out_dir, "events.csv"))
    return run


# ---- metrics ---------------------------------------------------------------------------------------------

def at_w(run, column, w):
    """`column` of the time series where the mean w first falls to w [%] (linear between samples); nan
    when the run never got there."""
    ts = run["ts"]
    if column not in ts or "w_mean_pct" not in ts or len(ts["w_mean_pct"]) == 0:
        return math.nan
    wm, y = ts["w_mean_pct"], ts[column]
    if wm[0] <= w:
        return float(y[0])
    for k in range(1, len(wm)):
        if wm[k] <= w:
            f = (wm[k - 1] - w) / (wm[k - 1] - wm[k]) if wm[k - 1] != wm[k] else 1.0
            return float(y[k - 1] + f * (y[k] - y[k - 1]))
    return math.nan


def at_t(run, column, t_h):
    """`column` of the time series at physical time t [h] (linear); nan past the run's end."""
    ts = run["ts"]
    if column not in ts or len(ts.get("time_h", [])) == 0:
        return math.nan
    t, y = ts["time_h"], ts[column]
    if t_h < t[0] or t_h > t[-1] + 1e-9:
        return math.nan
    return float(np.interp(t_h, t, y))


def time_at_w(run, w):
    return at_w(run, "time_h", w)


def events_until(run, type_name, w=None, t_h=None):
    """Bond breaks of type ("soil-soil" | "soil-boundary") while the mean w was still ≥ w [%] (or the time
    ≤ t_h [h]); from events.csv, which holds every break."""
    ev = run["ev"]
    if "type" not in ev:
        return math.nan
    mask = ev["type"] == type_name
    if w is not None:
        mask &= ev["w_mean_pct"] >= w
    if t_h is not None:
        mask &= ev["time_h"] <= t_h
    return int(np.count_nonzero(mask))


def first_event(run, type_name):
    """(time_h, w_mean_pct) of the first break of a type, or (nan, nan)."""
    ev = run["ev"]
    if "type" not in ev:
        return math.nan, math.nan
    idx = np.nonzero(ev["type"] == type_name)[0]
    if len(idx) == 0:
        return math.nan, math.nan
    k = idx[np.argmin(ev["time_h"][idx])]
    return float(ev["time_h"][k]), float(ev["w_mean_pct"][k])


def first_macro_w(run):
    s = run["summary"] or {}
    fm = s.get("first_macro_crack")
    return float(fm["w_mean_pct"]) if fm else math.nan


def final_blocks(run):
    s = run["summary"] or {}
    b = s.get("blocks", {})
    return float(b["final"]) if "final" in b else math.nan


def macro_cracks(run):
    """Block rises after the start: the number of times the intact soil–soil network split further."""
    s = run["summary"] or {}
    b = s.get("blocks", {})
    if "final" not in b:
        return math.nan
    return float(b["final"] - b.get("initial", 1))


def bond_count(run, type_key):
    s = run["summary"] or {}
    return float(s.get("bonds", {}).get(type_key, math.nan))


def wt_max_deviation(run, ref):
    """max |w_mean(t) − w_mean_ref(t)| [percentage points] over the times both runs cover (at the reference's
    sample times)."""
    a, b = run["ts"], ref["ts"]
    if len(a.get("time_h", [])) < 2 or len(b.get("time_h", [])) < 2:
        return math.nan
    t_end = min(a["time_h"][-1], b["time_h"][-1])
    t = b["time_h"][b["time_h"] <= t_end + 1e-12]
    return float(np.max(np.abs(np.interp(t, a["time_h"], a["w_mean_pct"]) - np.interp(t, b["time_h"], b["w_mean_pct"]))))


def stage_seconds_per_hour(run):
    """{stage: wall seconds per physical hour} from summary.json stage_seconds and final.time_h."""
    s = run["summary"] or {}
    hours = s.get("final", {}).get("time_h", 0.0)
    st = s.get("stage_seconds", {})
    if not st or hours <= 0:
        return {}
    return {k: v / hours for k, v in st.items()}


def ok(run):
    """Whether the run finished with status ok."""
    return str(((run["summary"] or {}).get("status") or {}).get("code", "")).lower() == "ok"


def sim_wall(run):
    s = run["summary"] or {}
    return float(s.get("wall_seconds", math.nan))


def fmt(v, nd=2):
    """A number for a Markdown table: None/nan as a dash, ints without a fraction, floats with nd digits."""
    if v is None:
        return "–"
    if isinstance(v, str):
        return v
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    v = float(v)
    if math.isnan(v):
        return "–"
    if math.isinf(v):
        return "∞"
    return f"{v:.{nd}f}"


def md_table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    for r in rows:
        out.append("| " + " | ".join(str(c) for c in r) + " |")
    return "\n".join(out)


def replace_block(path, tag, text):
    """Puts `text` between `<!-- tag:begin -->` and `<!-- tag:end -->` in a Markdown file (appends the block
    when the markers are missing; makes the file when it is missing)."""
    begin, end = f"<!-- {tag}:begin -->", f"<!-- {tag}:end -->"
    block = f"{begin}\n{text.rstrip()}\n{end}"
    old = open(path).read() if os.path.exists(path) else ""
    if begin in old and end in old:
        pre = old[: old.index(begin)]
        post = old[old.index(end) + len(end):]
        new = pre + block + post
    else:
        new = (old.rstrip() + "\n\n" if old else "") + block + "\n"
    with open(path, "w") as f:
        f.write(new)
