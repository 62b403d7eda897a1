"""tests/benchmark/study_runs.py's run_measured: each run's CPU seconds are its own, also when another run
of the same process ends while it runs (the paper report runs two at once), and a run past its time limit
is killed with exit code 124."""

import os
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "benchmark"))
import study_runs  # noqa: E402

BUSY = [sys.executable, "-c", "import time\nt = time.process_time()\nwhile time.process_time() - t < {}: pass"]


def busy(seconds):
    return [BUSY[0], BUSY[1], BUSY[2].format(seconds)]


def test_a_runs_cpu_seconds_leave_out_a_run_that_ended_beside_it():
    with tempfile.TemporaryFile("w") as log_long, tempfile.TemporaryFile("w") as log_short:
        short = {}
        beside = threading.Thread(target=lambda: short.update(r=study_runs.run_measured(busy(0.6), log_short)))
        t0 = time.monotonic()
        beside.start()
        rc, cpu = study_runs.run_measured([sys.executable, "-c", "import time; time.sleep(2.0)"], log_long)
        beside.join()
        assert time.monotonic() - t0 >= 2.0
    assert rc == 0 and short["r"][0] == 0
    assert short["r"][1] >= 0.5  # the busy run's own CPU
    assert cpu < 0.3, f"the sleeping run was charged {cpu:.2f} CPU s (the other run's 0.6 s?)"


def test_an_exit_code_comes_back_and_a_run_past_its_limit_is_killed_with_124():
    with tempfile.TemporaryFile("w") as log:
        assert study_runs.run_measured([sys.executable, "-c", "raise SystemExit(3)"], log)[0] == 3
        t0 = time.monotonic()
        rc, _ = study_runs.run_measured([sys.executable, "-c", "import time; time.sleep(30)"], log, timeout_s=0.5)
    assert rc == 124
    assert time.monotonic() - t0 < 10
