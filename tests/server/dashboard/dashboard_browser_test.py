#!/usr/bin/python3
"""Tests for server/dashboard/ in a real browser: headless Chromium (Debian's chromium + chromium-driver,
driven by python3-selenium) against a real mudcrackd running a real `demo`. It signs in (a wrong token is
refused; the token stays out of the URL), sees alice's job in the list and not bob's, watches the plots
gain points while the job runs, sees the final crack map appear, finds bob's job unreachable, resubmits
a job and compares two; then opens a real 2-member demo ensemble in the studies view (children, aggregate,
plot against each child's summary.json), finds bob's study unreachable and cancels a running study.
Starts the daemon, its users and jobs in a temporary directory, and removes them.

  dashboard_browser_test.py BIN_DIR [--screenshots DIR]

With --screenshots DIR it also writes dashboard-jobs.png, dashboard-job.png, dashboard-compare.png,
dashboard-studies.png and dashboard-study.png there
(docs/figures/ holds them: `dashboard_browser_test.py build/bin --screenshots docs/figures`).
Waits are event waits with generous timeouts (a loaded 2-core CI box), never fixed sleeps.
"""
import argparse
import csv
import json
import os
import re
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time

try:
    from selenium import webdriver
    from selenium.common.exceptions import StaleElementReferenceException
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import Select, WebDriverWait
except ImportError as e:  # pragma: no cover - a missing dependency, named
    sys.exit("dashboard_browser_test: python3-selenium is missing (%s); run deploy/install-deps.sh" % e)

CHROMEDRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
START_S = 60      # the daemon and the browser start
RUN_S = 900       # a demo run on a loaded box
STEP_S = 120      # one page update


class Failure(Exception):
    pass


def check(cond, message):
    if not cond:
        raise Failure(message)


def wait(driver, what, fn, timeout):
    """Polls fn(driver) until it is truthy; fails naming `what` after `timeout` seconds."""
    try:
        return WebDriverWait(driver, timeout, poll_frequency=0.25).until(lambda d: fn(d))
    except Exception as e:
        raise Failure("timed out after %d s waiting for %s (%s)" % (timeout, what, type(e).__name__))


class Daemon:
    def __init__(self, bin_dir, root):
        self.bin_dir, self.root = bin_dir, root
        self.data = os.path.join(root, "data")
        self.out_path = os.path.join(root, "daemon.out")
        self.proc = None

    def add_user(self, name, admin=False):
        argv = [os.path.join(self.bin_dir, "mudcrackd"), "user", "add", name, "--data", self.data] + (["--admin"] if admin else [])
        out = subprocess.run(argv, check=True, capture_output=True, text=True, timeout=START_S).stdout
        token = out.splitlines()[0].strip()
        check(token.startswith("mct_"), "user add printed no token: %r" % out)
        return token

    def start(self):
        self.out = open(self.out_path, "w")
        self.proc = subprocess.Popen(
            [os.path.join(self.bin_dir, "mudcrackd"), "--data", self.data, "--listen", "127.0.0.1:0",
             "--http-listen", "127.0.0.1:0", "--workers", "2", "--cores", "2"],
            stdout=self.out, stderr=subprocess.STDOUT, env=dict(os.environ, OMP_WAIT_POLICY="passive"))
        deadline = time.monotonic() + START_S
        while time.monotonic() < deadline:
            text = open(self.out_path).read()
            grpc = re.search(r"listening on \S+ \(port (\d+)", text)
            http = re.search(r"dashboard HTTP endpoint on \S+ \(port (\d+)\)", text)
            if grpc and http:
                self.grpc_port, self.http_port = int(grpc.group(1)), int(http.group(1))
                return
            check(self.proc.poll() is None, "mudcrackd exited: " + text)
            time.sleep(0.1)
        raise Failure("mudcrackd did not report its ports within %d s: %s" % (START_S, open(self.out_path).read()))

    def cli(self, token, *args):
        """`mudcrack ARGS` as the user of `token`; its stdout, stripped."""
        env = dict(os.environ, MUDCRACK_SERVER="127.0.0.1:%d" % self.grpc_port, MUDCRACK_TOKEN=token,
                   HOME=self.root, XDG_CONFIG_HOME=os.path.join(self.root, "config"))
        r = subprocess.run([os.path.join(self.bin_dir, "mudcrack"), *args], capture_output=True, text=True, env=env,
                           timeout=START_S)
        check(r.returncode == 0, "mudcrack %s failed: %s" % (args[0], r.stderr))
        return r.stdout.strip()

    def submit(self, token, preset, *overrides):
        return self.cli(token, "submit", preset, "--quiet", *[a for o in overrides for a in ("--set", o)])

    def submit_study(self, token, preset, plan, *overrides):
        """A study of `preset` (plan: the CLI's flags, e.g. ["--ensemble", "2"]); its id."""
        return self.cli(token, "study", "submit", preset, "--quiet", *plan, *[a for o in overrides for a in ("--set", o)])

    def stop(self):
        if self.proc and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=60)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        if self.proc:
            self.out.close()


def browser(root):
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--no-first-run",
                "--disable-extensions", "--window-size=1400,1500", "--user-data-dir=" + os.path.join(root, "chromium")):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    driver.set_page_load_timeout(START_S)
    return driver


def click(driver, what, css=None, link_text=None):
    """Clicks an element the page may redraw at any poll: finds it afresh and retries if it went stale."""
    def attempt(d):
        try:
            found = d.find_elements(By.LINK_TEXT, link_text) if link_text else d.find_elements(By.CSS_SELECTOR, css)
            if not found or not found[0].is_displayed() or not found[0].is_enabled():
                return False
            found[0].click()
            return True
        except StaleElementReferenceException:
            return False
    wait(driver, what, attempt, STEP_S)


def visible(driver, css):
    found = driver.find_elements(By.CSS_SELECTOR, css)
    return found[0] if found and found[0].is_displayed() else None


def sign_in(driver, token):
    box = wait(driver, "the sign-in form", lambda d: visible(d, "#token"), STEP_S)
    box.clear()
    box.send_keys(token)
    driver.find_element(By.CSS_SELECTOR, "#signin-form button").click()


def plot_state(driver):
    """The job page's state badge and its w(t) plot's number of points, read at one moment."""
    return driver.execute_script(
        "const p = document.querySelector('#plot-w'); const s = document.querySelector('#job-state');"
        "return [s ? s.textContent : '', p && p.dataset.points ? parseInt(p.dataset.points) : 0,"
        "        !document.querySelector('#view-job').hidden];")


def study_children(driver):
    """The study page's child rows as dicts (index, job, label, state, w, macro), read at one moment."""
    return driver.execute_script(
        "return [...document.querySelectorAll('#study-children tbody tr')].map((r) => ({index: r.dataset.child,"
        " job: r.dataset.jobId, state: r.dataset.state, label: r.cells[2].textContent, w: r.cells[6].textContent,"
        " macro: r.cells[10].textContent}));")


def aggregate_row(driver, metric):
    """The cells of the study page's aggregate row of `metric` ([n, mean, sd, min, max]), or None."""
    return driver.execute_script(
        "const r = document.querySelector('#study-aggregate tr[data-metric=\"%s\"]');"
        "return r ? [...r.cells].slice(1).map((c) => c.textContent) : null;" % metric)


def check_studies(driver, daemon, base, alice, bob, shots):
    """The studies view against a real 2-member demo ensemble: the list (kind, owner, counts; not bob's
    study), the study page's children with their results as each child's summary.json has them, the
    aggregate's mean and spread of the first macro-crack's w, the per-seed plot, another metric chosen,
    bob's study not found, and a running study cancelled from the page."""
    short = ("stop.end_time_h=0.1", "output.hdf5=false", "threads=1")
    bobs = daemon.submit_study(bob, "demo", ["--ensemble", "1"], "stop.end_time_h=0.01", "output.hdf5=false")
    study = daemon.submit_study(alice, "demo", ["--ensemble", "2", "--first-seed", "1", "--name", "scatter"], *short)
    driver.get(base + "/dashboard/#/studies")
    row = wait(driver, "study %s in the list" % study, lambda d: d.execute_script(
        "const r = document.querySelector('tr[data-study-id=\"%s\"]'); return r ? r.textContent : null;" % study), STEP_S)
    check("scatter" in row and "ensemble" in row and "alice" in row, "the study's row lacks name, kind or owner: " + row)
    check(not driver.find_elements(By.CSS_SELECTOR, 'tr[data-study-id="%s"]' % bobs), "alice's list shows bob's study")
    wait(driver, "study %s listed as 2 of 2 children done" % study, lambda d: "2 of 2" in d.execute_script(
        "return document.querySelector('tr[data-study-id=\"%s\"]').cells[5].textContent;" % study), RUN_S)
    print("ok: the study list shows study %s and not bob's %s" % (study, bobs))
    if shots:
        driver.set_window_size(1400, 360)
        driver.save_screenshot(os.path.join(shots, "dashboard-studies.png"))
        driver.set_window_size(1400, 1000)

    click(driver, "the link to study %s" % study, css='tr[data-study-id="%s"] a' % study)
    wait(driver, "study %s to succeed" % study, lambda d: d.find_element(By.ID, "study-state").text in ("SUCCEEDED", "FAILED", "CANCELLED"), RUN_S)
    check(driver.find_element(By.ID, "study-state").text == "SUCCEEDED", "study ended " + driver.find_element(By.ID, "study-state").text)
    children = wait(driver, "both children with their first macro-crack", lambda d: (lambda c: c if len(c) == 2 and all(
        x["macro"] != "—" for x in c) else None)(study_children(d)), STEP_S)
    check([c["label"] for c in children] == ["seed=1", "seed=2"], "the children's labels: %s" % children)
    macro = []
    for c in children:
        summary = json.load(open(os.path.join(daemon.data, "jobs", c["job"], "summary.json")))
        check(c["state"] == "SUCCEEDED", "child %s is %s" % (c["job"], c["state"]))
        check(c["w"] == "%.1f" % summary["final"]["w_mean_pct"], "child %s shows w %s, its summary %r" % (c["job"], c["w"], summary["final"]))
        macro.append(summary["first_macro_crack"]["w_mean_pct"])
        check(c["macro"] == "%.1f" % macro[-1], "child %s shows a first macro-crack at w %s, its summary %.3f" % (c["job"], c["macro"], macro[-1]))
    agg = aggregate_row(driver, "first_macro_crack_w_mean_pct")
    expect = ["2", "%.2f" % statistics.mean(macro), "± %.2f" % statistics.stdev(macro), "%.2f" % min(macro), "%.2f" % max(macro)]
    check(agg == expect, "the aggregate of the first macro-crack's w: %s, expected %s" % (agg, expect))
    points = lambda d: int(d.find_element(By.ID, "study-plot").get_attribute("data-points") or 0)
    check(points(driver) == 2, "the per-seed plot has %d points" % points(driver))
    check("Study %s — scatter" % study in driver.find_element(By.ID, "study-title").text, "the study's title")
    facts = driver.find_element(By.ID, "study-facts").text
    check("2 packing seeds from 1" in facts and "2 succeeded" in facts, "the study's facts: " + facts)
    print("ok: study %s shows its children as their summaries have them and the first macro-crack at w %s" % (study, agg[1] + " " + agg[2]))
    if shots:
        driver.set_window_size(1400, 1000)
        driver.execute_script("window.scrollTo(0, 0)")
        driver.save_screenshot(os.path.join(shots, "dashboard-study.png"))
        driver.set_window_size(1400, 1000)
    Select(driver.find_element(By.ID, "study-metric")).select_by_value("wall_s")
    wait(driver, "the aggregate to mark the engine wall time", lambda d: d.execute_script(
        "const r = document.querySelector('#study-aggregate tr.plotted'); return r && r.dataset.metric === 'wall_s';"), STEP_S)
    check(points(driver) == 2, "the wall-time plot has %d points" % points(driver))

    driver.get(base + "/dashboard/#/study/" + bobs)
    err = wait(driver, "the refusal of bob's study", lambda d: visible(d, "#study-error"), STEP_S)
    check("not found" in err.text, "bob's study was not refused as not found: " + err.text)
    check(visible(driver, "#study-body") is None, "bob's study's body is shown")
    print("ok: bob's study is not found")

    long_one = daemon.submit_study(alice, "demo", ["--ensemble", "1"], "stop.end_time_h=100000", "output.hdf5=false", "threads=1")
    driver.get(base + "/dashboard/#/study/" + long_one)
    wait(driver, "study %s's child running" % long_one, lambda d: [c["state"] for c in study_children(d)] == ["RUNNING"], RUN_S)
    click(driver, "the study's cancel button", css="#study-cancel")
    wait(driver, "the cancel's confirmation", lambda d: d.switch_to.alert, STEP_S).accept()
    wait(driver, "study %s cancelled" % long_one, lambda d: d.find_element(By.ID, "study-state").text == "CANCELLED", RUN_S)
    check([c["state"] for c in study_children(driver)] == ["CANCELLED"], "the cancelled study's child is not cancelled")
    check(visible(driver, "#study-cancel") is None, "a cancelled study still offers Cancel")
    print("ok: study %s cancelled from its page" % long_one)


# a calibration small enough for the test: one parameter of demo, one run per evaluation, three evaluations
TINY_CALIBRATION = {
    "name": "tiny",
    "parameters": [{"name": "mould_strength", "field": "bond.mould_strength_factor", "lower": 0.5, "upper": 2}],
    "experiments": [{"name": "demo", "case": {"preset": "demo"},
                     "set": ["stop.end_time_h=0.1", "output.hdf5=false", "threads=1"]}],
    "targets": [{"name": "macro_w", "experiment": "demo", "observable": "summary.first_macro_crack.w_mean_pct",
                 "value": 150, "tolerance": 5}],
    "budget": {"max_evaluations": 3},
}


def check_calibration_study(driver, daemon, base, alice, shots):
    """A real 3-evaluation calibration in the studies view: its objective per evaluation plotted and its fit
    (best objective, the parameter there, the target's mean) as the study's calibration.csv has them."""
    spec = os.path.join(daemon.root, "tiny-calibration.json")
    with open(spec, "w") as f:
        json.dump(TINY_CALIBRATION, f)
    study = daemon.cli(alice, "study", "submit", "--calibration", spec, "--quiet")
    driver.get(base + "/dashboard/#/study/" + study)
    wait(driver, "calibration %s to finish" % study, lambda d: d.find_element(By.ID, "study-state").text in ("SUCCEEDED", "FAILED", "CANCELLED"), RUN_S)
    check(driver.find_element(By.ID, "study-state").text == "SUCCEEDED", "calibration ended " + driver.find_element(By.ID, "study-state").text)
    with open(os.path.join(daemon.data, "studies", study, "calibration.csv")) as f:
        logged = list(csv.DictReader(f))
    check(len(logged) == 3, "calibration.csv has %d evaluations" % len(logged))
    best = min(logged, key=lambda r: float(r["objective"]))
    wait(driver, "the objective of each evaluation plotted", lambda d: int(d.find_element(By.ID, "study-plot").get_attribute("data-points") or 0) == 3, STEP_S)
    fit = driver.find_element(By.ID, "study-fit").text
    check("%.4f at evaluation e%s" % (float(best["objective"]), best["evaluation"]) in fit,
          "the fit does not show the best objective %s of e%s: %s" % (best["objective"], best["evaluation"], fit))
    check("mould_strength %.5f" % float(best["mould_strength"]) in fit, "the fit lacks the best point's parameter: " + fit)
    check("macro_w 150.000 5.000 %.3f" % float(best["macro_w"]) in fit, "the fit lacks the target's mean there: " + fit)
    facts = driver.find_element(By.ID, "study-facts").text
    check("3 of at most 3 evaluations" in facts, "the calibration's facts: " + facts)
    print("ok: calibration %s shows 3 evaluations and its best objective %.4f (e%s)" % (study, float(best["objective"]), best["evaluation"]))
    if shots:
        driver.set_window_size(1400, 800)
        driver.execute_script("window.scrollTo(0, 0)")
        driver.save_screenshot(os.path.join(shots, "dashboard-calibration.png"))
        driver.set_window_size(1400, 1000)


def run(bin_dir, shots):
    root = tempfile.mkdtemp(prefix="mudcrack-dashboard-")
    daemon = Daemon(bin_dir, root)
    driver = None
    try:
        alice = daemon.add_user("alice")
        bob = daemon.add_user("bob")
        daemon.start()
        base = "http://127.0.0.1:%d" % daemon.http_port
        bobs = daemon.submit(bob, "column", "stop.end_time_h=1")
        driver = browser(root)

        # 1. a wrong token is refused and nothing is kept
        driver.get(base + "/")
        check(driver.current_url.startswith(base + "/dashboard/"), "/ did not lead to the page: " + driver.current_url)
        sign_in(driver, "mct_this_is_not_a_token")
        err = wait(driver, "the refusal of a wrong token", lambda d: visible(d, "#signin-error"), STEP_S)
        check("refused" in err.text, "the sign-in error does not say the token was refused: " + err.text)
        check(visible(driver, "#view-signin") is not None, "a wrong token left the sign-in view")
        check(driver.execute_script("return sessionStorage.getItem('mudcrack.token')") is None, "a refused token was kept")
        print("ok: a wrong token is refused")

        # 2. alice signs in: her token is in sessionStorage, never in the URL
        sign_in(driver, alice)
        wait(driver, "the job list", lambda d: visible(d, "#view-jobs"), STEP_S)
        check(alice not in driver.current_url, "the token is in the URL")
        check(driver.execute_script("return sessionStorage.getItem('mudcrack.token')") == alice, "the token is not in sessionStorage")
        wait(driver, "the user's name in the header", lambda d: "alice" in d.find_element(By.ID, "whoami").text, STEP_S)

        # 3. her demo appears in the list (polled), bob's job does not
        job = daemon.submit(alice, "demo")
        row = wait(driver, "job %s in the list" % job, lambda d: d.execute_script(
            "const r = document.querySelector('tr[data-job-id=\"%s\"]'); return r ? r.textContent : null;" % job), STEP_S)
        check("demo" in row and "alice" in row, "the row lacks preset or owner: " + row)
        check(not driver.find_elements(By.CSS_SELECTOR, 'tr[data-job-id="%s"]' % bobs), "alice's list shows bob's job")
        print("ok: the list shows job %s and not bob's %s" % (job, bobs))

        # 4. the job page's plots gain points while it runs
        click(driver, "the link to job %s" % job, css='tr[data-job-id="%s"] a' % job)
        first = wait(driver, "job %s running with a plotted point" % job,
                     lambda d: (lambda s: s if s[2] and s[0] == "RUNNING" and s[1] > 0 else None)(plot_state(d)), RUN_S)
        later = wait(driver, "the w(t) plot to gain points while job %s runs (had %d)" % (job, first[1]),
                     lambda d: (lambda s: s if s[1] > first[1] or s[0] != "RUNNING" else None)(plot_state(d)), RUN_S)
        check(later[0] == "RUNNING" and later[1] > first[1],
              "the job ended (%s) before the plot gained a point beyond %d" % (later[0], first[1]))
        for plot in ("#plot-type", "#plot-blocks"):
            check(int(driver.find_element(By.CSS_SELECTOR, plot).get_attribute("data-points") or 0) > 0, plot + " has no points")
        print("ok: w(t) went from %d to %d points while RUNNING" % (first[1], later[1]))

        # 5. it finishes; the final crack map appears (a decoded image) with the summary and downloads
        wait(driver, "job %s to succeed" % job,
             lambda d: d.find_element(By.ID, "job-state").text in ("SUCCEEDED", "FAILED", "CANCELLED"), RUN_S)
        check(driver.find_element(By.ID, "job-state").text == "SUCCEEDED", "job ended " + driver.find_element(By.ID, "job-state").text)
        wait(driver, "the final crack map", lambda d: d.execute_script(
            "const i = document.querySelector('img[data-name=\"crack_map_final.png\"]');"
            "return i && i.complete && i.naturalWidth > 0;"), STEP_S)
        wait(driver, "summary.json among the downloads", lambda d: d.find_elements(By.CSS_SELECTOR, '#job-artefacts a[data-name="summary.json"]'), STEP_S)
        summary = driver.find_element(By.ID, "job-summary").text
        check("final mean w" in summary, "the summary lacks the final state: " + summary)
        mode_points = int(driver.find_element(By.ID, "plot-mode").get_attribute("data-points") or 0)
        check(mode_points > 1, "the micro-cracks-by-mode plot has %d points" % mode_points)
        print("ok: job %s succeeded and its final crack map is shown" % job)
        # a second run with another packing, for the comparison below (it runs while we go on)
        varied = daemon.submit(alice, "demo", "seed=2")
        if shots:
            driver.set_window_size(1400, 2000)
            driver.execute_script("window.scrollTo(0, 0)")
            driver.save_screenshot(os.path.join(shots, "dashboard-job.png"))
            driver.set_window_size(1400, 1000)

        # 6. bob's job is not reachable by alice: the page says not found and shows none of it
        driver.get(base + "/dashboard/#/job/" + bobs)
        err = wait(driver, "the refusal of bob's job", lambda d: visible(d, "#job-error"), STEP_S)
        check("not found" in err.text, "bob's job was not refused as not found: " + err.text)
        check(visible(driver, "#job-body") is None, "bob's job's body is shown")
        driver.get(base + "/dashboard/#/job/01x")
        err = wait(driver, "the refusal of an odd id", lambda d: visible(d, "#job-error"), STEP_S)
        check("job id" in err.text, "an odd id was not refused as malformed: " + err.text)
        print("ok: bob's job and an odd id are refused")

        # 7. resubmit from the page, then compare the two runs
        driver.get(base + "/dashboard/#/job/" + job)
        click(driver, "the resubmit button", css="#job-resubmit")
        wait(driver, "the resubmitted job's page", lambda d: re.search(r"#/job/(\d+)$", d.current_url)
             and not d.current_url.endswith("/" + job), STEP_S)
        second = re.search(r"#/job/(\d+)$", driver.current_url).group(1)
        driver.get(base + "/dashboard/#/jobs")
        if shots:  # the list with two runs under way, then the comparison of finished runs
            def row_state(d, jid):  # the row's state and its progress percentage
                return d.execute_script("const r = document.querySelector('tr[data-job-id=\"%s\"]');"
                                        "return r ? [r.dataset.state, parseInt(r.cells[6].textContent)] : ['', 0];" % jid)
            wait(driver, "jobs %s and %s running past 20 %%" % (second, varied),
                 lambda d: all(st == "RUNNING" and pct >= 20 for st, pct in (row_state(d, second), row_state(d, varied))), RUN_S)
            driver.set_window_size(1400, 420)
            driver.save_screenshot(os.path.join(shots, "dashboard-jobs.png"))
            driver.set_window_size(1400, 1000)
            wait(driver, "jobs %s and %s to finish" % (second, varied),
                 lambda d: row_state(d, second)[0] == "SUCCEEDED" and row_state(d, varied)[0] == "SUCCEEDED", RUN_S)
        for jid in (job, varied):
            click(driver, "job %s's checkbox" % jid, css='tr[data-job-id="%s"] input' % jid)
        click(driver, "the compare button", css="#compare-selected")
        wait(driver, "both jobs' columns in the comparison", lambda d: len(d.find_elements(By.CSS_SELECTOR, "#compare-table tr:first-child td")) == 2, STEP_S)
        check(re.search(r"#/compare/%s,%s$" % (job, varied), driver.current_url) or re.search(r"#/compare/%s,%s$" % (varied, job), driver.current_url),
              "the comparison's address does not name the two jobs: " + driver.current_url)
        wait(driver, "the comparison's w(t)", lambda d: int(d.find_element(By.ID, "cmp-w").get_attribute("data-points") or 0) > 0, STEP_S)
        if shots:
            wait(driver, "the comparison's final state", lambda d: "RUNNING" not in d.find_element(By.ID, "compare-table").text, STEP_S)
            driver.set_window_size(1400, 1300)
            driver.save_screenshot(os.path.join(shots, "dashboard-compare.png"))
        print("ok: resubmitted as job %s; compared job %s with job %s" % (second, job, varied))

        # 8. the studies view, against a real ensemble
        check_studies(driver, daemon, base, alice, bob, shots)
        check_calibration_study(driver, daemon, base, alice, shots)

        # 9. no script error or policy violation on the way (refused requests are logged by Chromium as
        #    failed resources; those are expected)
        problems = [e["message"] for e in driver.get_log("browser")
                    if e["level"] == "SEVERE" and "Failed to load resource" not in e["message"]]
        check(not problems, "browser console errors: %s" % problems)
        print("ok: no console errors")

        # 10. signing out forgets the token
        click(driver, "the sign-out button", css="#signout")
        wait(driver, "the sign-in view after signing out", lambda d: visible(d, "#view-signin"), STEP_S)
        check(driver.execute_script("return sessionStorage.getItem('mudcrack.token')") is None, "sign-out kept the token")
        print("ok: sign-out forgets the token")
    except Failure:
        # what the daemon and the page said, for the CI log
        print("--- mudcrackd's log (last 40 lines):")
        print("".join(open(daemon.out_path).readlines()[-40:]) if os.path.exists(daemon.out_path) else "(none)")
        if driver:
            print("--- the page at %s:\n%s" % (driver.current_url, driver.find_element(By.TAG_NAME, "body").text[:3000]))
            print("--- the browser's console:", [e["message"] for e in driver.get_log("browser")][-20:])
        raise
    finally:
        if driver:
            driver.quit()
        daemon.stop()
        shutil.rmtree(root, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("bin_dir")
    ap.add_argument("--screenshots", help="write the dashboard's screenshots into this folder")
    a = ap.parse_args()
    for path, package in ((CHROMIUM, "chromium"), (CHROMEDRIVER, "chromium-driver")):
        if not os.access(path, os.X_OK):
            sys.exit("dashboard_browser_test: %s not found (Debian package %s); run deploy/install-deps.sh" % (path, package))
    if a.screenshots:
        os.makedirs(a.screenshots, exist_ok=True)
    try:
        run(os.path.abspath(a.bin_dir), a.screenshots)
    except Failure as e:
        print("FAILED: %s" % e)
        return 1
    print("dashboard_browser_test: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
