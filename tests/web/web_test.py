#!/usr/bin/python3
"""Browser tests of the labeling and study pages: headless Debian Chromium driven by Selenium.

Usage: web_test.py --stylecost BIN --work DIR {labeling,study,bad_requests}

labeling:     a batch answered by button and key with one undo, checked in the database; an
              undo refused once the batch was used; two browsers answering at once; the whole
              run killed with SIGKILL mid-batch and restarted: nothing committed is lost and the
              page resumes at the first unanswered query; the run completes.
study:        (after labeling) a Study 1 and a Study 2 participant through consent, every page
              and the finish page; a reload resumes; --export writes the CSVs and the report
              shows the people's results.
bad_requests: malformed JSON, an unknown query, path traversal, a missing token on a
              non-local bind, a bad labeler name.
"""
import argparse
import json
import os
import re
import shutil
import socket
import signal
import sqlite3
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

HERE = os.path.dirname(os.path.abspath(__file__))
EXPERIMENT = os.path.join(HERE, "tiny_human.yaml")
ARGS = None


def fail(msg):
    raise AssertionError(msg)


def check(cond, msg):
    if not cond:
        fail(msg)


class Label:
    """`stylecost label` (or `study`) in its own process group; its URL from stderr."""

    def __init__(self, cmd, marker):
        self.log = tempfile.TemporaryFile(mode="w+")
        self.p = subprocess.Popen(cmd, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True,
                                  start_new_session=True)
        self.lines = []
        self.url = None
        deadline = time.time() + 120
        while time.time() < deadline:
            line = self.p.stderr.readline()
            if not line:
                break
            self.lines.append(line)
            m = re.search(marker + r"(http://\S+)", line)
            if m:
                self.url = m.group(1)
                break
        check(self.url, "no URL from %s: %s" % (cmd, "".join(self.lines)))
        threading.Thread(target=self._drain, daemon=True).start()

    def _drain(self):
        for line in self.p.stderr:
            self.lines.append(line)

    def base(self):
        return re.match(r"(http://[^/]+)", self.url).group(1)

    def token(self):
        return re.search(r"token=([0-9a-f]+)", self.url).group(1)

    def page(self, extra):
        """The printed URL (with its token) plus more query parameters."""
        return self.url + ("&" if "?" in self.url else "?") + extra

    def api(self, path):
        """A path of this server with the access token."""
        return self.base() + path + ("&" if "?" in path else "?") + "token=" + self.token()

    def kill(self):
        try:
            os.killpg(self.p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        self.p.wait()

    def wait(self, timeout):
        try:
            return self.p.wait(timeout)
        except subprocess.TimeoutExpired:
            self.kill()
            fail("timed out; output:\n" + "".join(self.lines))


def browser():
    return browser_with([])


def browser_with(extra):
    """Headless Chromium with more command-line switches."""
    o = webdriver.ChromeOptions()
    for a in extra:
        o.add_argument(a)
    for a in ("--headless=new --no-sandbox --disable-gpu --disable-quic --no-first-run "
              "--disable-background-networking --disable-component-update --disable-sync "
              "--disable-dev-shm-usage --autoplay-policy=no-user-gesture-required").split():
        o.add_argument(a)
    o.add_argument("--user-data-dir=" + tempfile.mkdtemp(prefix="stylecost-chromium-"))
    o.binary_location = "/usr/bin/chromium"
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)


def db(run):
    c = sqlite3.connect("file:%s?mode=ro" % os.path.join(run, "people.sqlite"), uri=True, timeout=10)
    c.row_factory = sqlite3.Row
    return c


def answers(run):
    with db(run) as c:
        return [dict(r) for r in c.execute("SELECT * FROM answers ORDER BY seq")]


def current(run):
    return [a for a in answers(run) if a["undone"] is None]


def shown(d):
    return d.execute_script("return document.body.dataset.query || ''")


def wait_query(d, not_this=None, timeout=90):
    """Waits until the page shows a query (other than not_this) with its buttons enabled."""
    WebDriverWait(d, timeout, 0.05).until(
        lambda d: shown(d) and shown(d) != not_this and d.find_element(By.ID, "btn-a").is_enabled())
    return shown(d)


def wait_videos(d):
    """Both videos decode in Chromium and play, in sync."""
    WebDriverWait(d, 30, 0.1).until(lambda d: d.execute_script(
        "const a=document.getElementById('video-a'),b=document.getElementById('video-b');"
        "return a.readyState>=2&&b.readyState>=2&&a.videoWidth>0&&!a.paused&&!b.paused"))
    gaps = []
    for _ in range(10):  # in sync: the two play positions agree (a loaded machine may lag once)
        t = d.execute_script("const a=document.getElementById('video-a'),b=document.getElementById('video-b');"
                             "return [a.currentTime,b.currentTime,a.videoWidth,a.videoHeight]")
        gaps.append(abs(t[0] - t[1]))
        if gaps[-1] < 0.15:
            break
        time.sleep(0.1)
    check(min(gaps) < 0.15, "videos out of sync: %s" % gaps)
    check(t[2] == 480 and t[3] == 360, "unexpected video size %s" % t)


def answer_by(d, how, q):
    if how in ("A", "B", "tie"):
        d.find_element(By.ID, {"A": "btn-a", "B": "btn-b", "tie": "btn-tie"}[how]).click()
    else:  # a key
        d.find_element(By.TAG_NAME, "body").send_keys(how)
    WebDriverWait(d, 30, 0.05).until(lambda d: shown(d) != q)
    err = d.find_element(By.ID, "error").text
    check(err == "", "page error after answering %s: %s" % (q, err))


def label_cmd(run, fresh):
    return [ARGS.stylecost, "label", EXPERIMENT, "-o", run, "--port", "0", "-j", "1"] + (["--fresh"] if fresh else [])


def post(url, body, token=None):
    data = body if isinstance(body, bytes) else json.dumps(body).encode()
    req = urllib.request.Request(url, data=data, headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=10) as r:
            return r.status, json.loads(r.read() or b"{}")
    except urllib.error.HTTPError as e:
        body = e.read()
        try:
            return e.code, json.loads(body)
        except ValueError:
            return e.code, {"raw": body.decode(errors="replace")}


def get(url):
    try:
        with urllib.request.urlopen(url, timeout=10) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()


def test_labeling():
    run = os.path.join(ARGS.work, "labeling")
    shutil.rmtree(run, ignore_errors=True)
    srv = Label(label_cmd(run, True), "labeling page: ")
    page = srv.page("labeler=alice")
    a = browser()
    try:
        # Batch 1: button, key, button, undo, then answer again; by alice.
        a.get(page)
        q1 = wait_query(a)
        check(q1 == "happy_featurized/1", "first query %s" % q1)
        check(a.find_element(By.ID, "question").text == "Which robot looks more happy?",
              "question: " + a.find_element(By.ID, "question").text)
        check(a.find_element(By.ID, "progress").text.startswith("0 of 12"), a.find_element(By.ID, "progress").text)
        wait_videos(a)
        a.set_window_size(1100, 800)
        a.save_screenshot(os.path.join(ARGS.work, "label_page.png"))
        answer_by(a, "A", q1)
        q2 = wait_query(a)
        answer_by(a, "b", q2)  # key B
        q3 = wait_query(a)
        answer_by(a, "tie", q3)
        q4 = wait_query(a)
        check(a.find_element(By.ID, "progress").text.startswith("3 of 12"), a.find_element(By.ID, "progress").text)
        cur = current(run)
        check([(x["query"], x["choice"], x["labeler"]) for x in cur] ==
              [(q1, "A", "alice"), (q2, "B", "alice"), (q3, "tie", "alice")], "database after 3: %s" % cur)
        a.find_element(By.ID, "btn-undo").click()
        WebDriverWait(a, 10, 0.05).until(lambda d: shown(d) == q3)  # the undone query comes back
        cur = current(run)
        check([x["query"] for x in cur] == [q1, q2], "database after undo: %s" % cur)
        undone = [x for x in answers(run) if x["undone"]]
        check(len(undone) == 1 and undone[0]["query"] == q3, "undone rows: %s" % undone)
        wait_query(a)
        answer_by(a, "B", q3)
        q4 = wait_query(a)
        check(q4 == "happy_featurized/4", "fourth query %s" % q4)
        answer_by(a, "A", q4)
        t_last = time.time()
        check({(x["query"], x["choice"]) for x in current(run)} ==
              {(q1, "A"), (q2, "B"), (q3, "B"), (q4, "A")}, "batch 1 in the database: %s" % current(run))
        # The page says the next queries are being prepared; then undo is refused.
        WebDriverWait(a, 30, 0.05).until(
            lambda d: "Preparing new queries" in d.find_element(By.ID, "status").text)
        q5 = wait_query(a, timeout=120)
        print("next batch shown %.1f s after the last answer of batch 1" % (time.time() - t_last))
        check(q5 == "happy_featurized/5", "first query of batch 2: %s" % q5)
        check(not a.find_element(By.ID, "btn-undo").is_enabled(), "undo enabled after the batch was used")
        st, body = post(srv.api("/api/label/undo"), {"labeler": "alice"})
        check(st == 409 and "already used for learning" in body.get("error", ""), "undo after use: %s %s" % (st, body))
        check(len(current(run)) == 4, "an undo after use changed the database")
        with db(run) as c:
            check(c.execute("SELECT COUNT(*) FROM queries WHERE consumed = 1").fetchone()[0] == 4, "consumed")
        # Batch 2: two browsers at once (alice and bob); the server hands them different queries.
        b = browser()
        try:
            b.get(srv.page("labeler=bob"))
            seen = {"alice": [], "bob": []}
            errors = []

            def batch2_done():  # noqa: E306
                return len([x for x in current(run) if 5 <= int(x["query"].split("/")[1]) <= 8]) == 4

            def work(d, who, choice):
                try:
                    while True:
                        WebDriverWait(d, 60, 0.05).until(
                            lambda d: batch2_done() or (shown(d) and d.find_element(By.ID, "btn-a").is_enabled()))
                        if batch2_done():
                            return
                        q = shown(d)
                        seen[who].append(q)
                        answer_by(d, choice, q)
                except Exception as e:  # noqa: BLE001
                    errors.append("%s: %r" % (who, e))
            ta = threading.Thread(target=work, args=(a, "alice", "A"))
            tb = threading.Thread(target=work, args=(b, "bob", "B"))
            # Both pages hold a query (leased to each) before either answers.
            WebDriverWait(b, 60, 0.05).until(lambda d: shown(d) and d.find_element(By.ID, "btn-a").is_enabled())
            check(shown(b) != shown(a), "both pages show %s" % shown(a))
            ta.start(); tb.start(); tb.join(); ta.join()
            check(not errors, "two browsers: %s" % errors)
            cur = [x for x in current(run) if 5 <= int(x["query"].split("/")[1]) <= 8]
            check(sorted(x["query"] for x in cur) == ["happy_featurized/%d" % i for i in range(5, 9)],
                  "batch 2 answers: %s" % cur)
            check({x["labeler"] for x in cur} == {"alice", "bob"}, "both labelers answered: %s" % cur)
            for x in cur:  # each answered with their own button
                check(x["choice"] == ("A" if x["labeler"] == "alice" else "B"), "answer %s" % x)
            check(not set(seen["alice"]) & set(seen["bob"]), "both were shown the same query: %s" % seen)
            # Batch 3: bob's page takes its first query; closing it gives the query back at once
            # (without waiting for the lease), so alice's page gets it.
            a.get("about:blank")
            WebDriverWait(b, 120, 0.05).until(lambda d: shown(d) and d.find_element(By.ID, "btn-a").is_enabled())
            check(shown(b) == "happy_featurized/9", "bob's page shows %s" % shown(b))
            b.get("about:blank")
            WebDriverWait(b, 10, 0.1).until(lambda d: not db(run).execute(
                "SELECT COUNT(*) FROM queries WHERE leased_by = 'bob'").fetchone()[0])
        finally:
            b.quit()
        a.get(page)
        # Batch 3: two answers, then SIGKILL of the whole run mid-batch.
        q9 = wait_query(a, timeout=120)
        check(q9 == "happy_featurized/9", "batch 3 starts with %s" % q9)
        answer_by(a, "A", q9)
        q10 = wait_query(a)
        answer_by(a, "B", q10)
        before = current(run)
        check(len(before) == 10, "10 answers before the kill: %s" % len(before))
        srv.kill()
        after = current(run)
        check(after == before, "answers changed by the kill")
        with open(os.path.join(run, "labels", "happy_featurized.jsonl")) as f:
            check(len(f.read().splitlines()) == 8, "label log holds the two used batches")
        # Restart: resumes; the page starts at the first unanswered query.
        srv = Label(label_cmd(run, False), "labeling page: ")
        a.get(srv.page("labeler=alice"))
        q11 = wait_query(a, timeout=120)
        check(q11 == "happy_featurized/11", "after the restart the page shows %s" % q11)
        check(current(run) == before, "the restart changed committed answers")
        check(a.find_element(By.ID, "progress").text.startswith("10 of 12"), a.find_element(By.ID, "progress").text)
        wait_videos(a)
        answer_by(a, "tie", q11)
        q12 = wait_query(a)
        answer_by(a, "A", q12)
        WebDriverWait(a, 60, 0.2).until(
            lambda d: "All labels are in" in d.find_element(By.ID, "status").text)
        rc = srv.wait(300)
        check(rc == 0, "the run exited %s:\n%s" % (rc, "".join(srv.lines)))
    finally:
        a.quit()
        srv.kill()
    m = json.load(open(os.path.join(run, "manifest.json")))
    check(m["status"] == "complete", "manifest status %s" % m["status"])
    log = [json.loads(x) for x in open(os.path.join(run, "labels", "happy_featurized.jsonl"))]
    check([x["query"] for x in log] == list(range(1, 13)), "label log queries %s" % [x["query"] for x in log])
    by_id = {x["query"]: x["choice"] for x in current(run)}
    for x in log:
        check(by_id["happy_featurized/%d" % x["query"]] == x["choice"], "label log differs from the database: %s" % x)
    cost = json.load(open(os.path.join(run, "costs", "happy_featurized.cost.json")))
    check(cost["training"]["rater"] == "human (labeling page)", "cost rater %s" % cost["training"].get("rater"))
    check(cost["training"]["labels"] == 12, "cost labels")
    print("labeling: ok")


def fill_study1(d, plan_page, styles):
    n = len(plan_page["motions"])
    fav = next(i for i, m in enumerate(plan_page["motions"]) if m["cost"] == "featurized")
    for i in range(n):
        d.find_element(By.ID, "free-%d" % i).send_keys("looks %s, robot %d" % ("cheerful" if i == fav else "plain", i + 1))
        for s in styles:
            v = 6 if i == fav else 3
            d.find_element(By.CSS_SELECTOR, "input[name='rate-%d-%s'][value='%d']" % (i, s, v)).click()
    d.find_element(By.CSS_SELECTOR, "input[name='choice'][value='%d']" % fav).click()


def fill_study2(d, plan_page, styles):
    n = len(plan_page["motions"])
    order = sorted(range(n), key=lambda i: plan_page["motions"][i]["cost"] == "ssd")  # learned first
    for s in styles:
        for rank, i in enumerate(order):
            d.find_element(By.ID, "rank-%s-%d" % (s, i)).send_keys(str(rank + 1))


def test_study():
    run = os.path.join(ARGS.work, "labeling")
    check(os.path.exists(os.path.join(run, "manifest.json")), "needs the labeling test's run")
    srv = Label([ARGS.stylecost, "study", run, "--port", "0"], "Study 1: ")
    d = browser()
    styles = json.load(open(os.path.join(run, "manifest.json")))["config"]["styles"]
    styles = [s["name"] for s in styles]
    codes = {}
    real = json.load(open(os.path.join(run, "metrics.json")))["motions"][0]["video"]
    st, _ = get(srv.api("/videos/" + real))
    check(st == 404, "a stimulus served under its real name (which names its cost): %s" % st)
    try:
        for study in (1, 2):
            d.get(srv.api("/study?s=%d" % study))
            WebDriverWait(d, 20).until(lambda d: d.find_elements(By.ID, "start"))
            d.find_element(By.ID, "start").click()
            WebDriverWait(d, 20).until(lambda d: d.find_elements(By.ID, "next"))
            check("Instructions" in d.find_element(By.ID, "content").text, "no instructions after consent")
            d.find_element(By.ID, "next").click()  # the instructions' Continue
            with db(run) as c:
                p = dict(c.execute("SELECT * FROM participants WHERE study = ? ORDER BY number DESC LIMIT 1",
                                   (study,)).fetchone())
            plan = json.loads(p["plan"])
            check(len(plan) >= 2, "study %d pages: %d" % (study, len(plan)))
            for k, page in enumerate(plan):
                WebDriverWait(d, 20).until(lambda d: d.find_elements(By.ID, "next") and
                                           d.find_element(By.ID, "progress").text == "page %d of %d" % (k + 1, len(plan)))
                WebDriverWait(d, 30, 0.1).until(lambda d: d.execute_script(
                    "return [...document.querySelectorAll('video')].every(v => v.readyState >= 2 && v.videoWidth > 0)"))
                if k == 0:
                    d.set_window_size(1250, 1000)
                    d.save_screenshot(os.path.join(ARGS.work, "study%d_page.png" % study))
                if k == 0:  # submitting before the clips played, or with nothing filled in, is refused
                    d.find_element(By.ID, "next").click()
                    check(d.find_element(By.ID, "error").text != "", "an empty page was accepted")
                # The answers open once every clip has played to its end (forced viewing).
                WebDriverWait(d, 60, 0.2).until(lambda d: d.execute_script(
                    "return !document.getElementById('answers').disabled"))
                (fill_study1 if study == 1 else fill_study2)(d, page, styles)
                d.find_element(By.ID, "next").click()
                if k == 0:  # a reload resumes at the next page
                    WebDriverWait(d, 20).until(lambda d: d.find_element(By.ID, "progress").text.startswith("page 2"))
                    d.refresh()
            WebDriverWait(d, 20).until(lambda d: d.find_elements(By.ID, "code"))
            code = d.find_element(By.ID, "code").text
            with db(run) as c:
                row = c.execute("SELECT code, finished FROM participants WHERE id = ?", (p["id"],)).fetchone()
                check(row["code"] == code and row["finished"], "completion code %s vs %s" % (code, dict(row)))
                check(c.execute("SELECT COUNT(*) FROM study_answers WHERE participant = ?", (p["id"],)).fetchone()[0]
                      == len(plan), "answers stored")
            codes[study] = (p, plan)
    finally:
        d.quit()
        srv.kill()
    r = subprocess.run([ARGS.stylecost, "study", run, "--export"], capture_output=True, text=True)
    check(r.returncode == 0, "export: %s %s" % (r.stdout, r.stderr))
    import csv
    rows = list(csv.DictReader(open(os.path.join(run, "human", "study1_ratings.csv"))))
    p1, plan1 = codes[1]
    check(len(rows) == sum(len(pg["motions"]) for pg in plan1) * len(styles), "study1 rows %d" % len(rows))
    for row in rows:
        check(int(row["rating"]) == (6 if row["cost"] == "featurized" else 3), "rating row %s" % row)
    ch = list(csv.DictReader(open(os.path.join(run, "human", "study1_choices.csv"))))
    check(len(ch) == len(plan1) and all(x["chosen_cost"] == "featurized" for x in ch), "choices %s" % ch)
    rk = list(csv.DictReader(open(os.path.join(run, "human", "study2_ranks.csv"))))
    check(rk and all((x["motion_cost"] == "ssd") == (x["position"] == "2") for x in rk), "ranks %s" % rk[:4])
    free = list(csv.DictReader(open(os.path.join(run, "human", "study1_free.csv"))))
    check(any("cheerful" in x["response"] for x in free), "free responses")
    st = json.load(open(os.path.join(run, "stats.json")))
    check("human" in st and st["human"]["study1_participants"] == 1, "stats.json human part")
    html = open(os.path.join(run, "report.html")).read()
    check("Human participants" in html and "plots/human_study1_ratings.png" in html, "report lacks the human results")
    check(os.path.exists(os.path.join(run, "plots", "human_study1_ratings.png")), "human plot")
    m = json.load(open(os.path.join(run, "manifest.json")))
    check("human/study1_ratings.csv" in m["files"], "manifest lists the export")
    print("study: ok")


def test_bad_requests():
    run = os.path.join(ARGS.work, "bad_requests")
    shutil.rmtree(run, ignore_errors=True)
    srv = Label(label_cmd(run, True) + ["--bind", "0.0.0.0"], "labeling page: ")
    try:
        check("token=" in srv.url, "a non-local bind printed no token: %s" % srv.url)
        token = re.search(r"token=([0-9a-f]+)", srv.url).group(1)
        base = "http://127.0.0.1:" + srv.base().rsplit(":", 1)[1]
        t = "?token=" + token
        st, _ = get(base + "/label")
        check(st == 401, "page without token: %s" % st)
        st, body = post(base + "/api/label/answer", {"labeler": "x", "query": "happy_featurized/1", "choice": "A"})
        check(st == 401 and "token" in body.get("error", ""), "answer without token: %s %s" % (st, body))
        st, body = post(base + "/api/label/answer?token=wrong", {"labeler": "x", "query": "q", "choice": "A"})
        check(st == 401, "wrong token: %s" % st)
        st, _ = get(base + "/label" + t)
        check(st == 200, "page with token: %s" % st)
        st, body = post(base + "/api/label/answer" + t, b"{not json")
        check(st == 400 and "malformed" in body["error"], "malformed JSON: %s %s" % (st, body))
        st, body = post(base + "/api/label/answer" + t, b"[1,2]")
        check(st == 400, "a JSON array body: %s" % st)
        st, body = post(base + "/api/label/answer" + t, {"labeler": "x", "query": "happy_featurized/999", "choice": "A"})
        check(st == 404 and "no such query" in body["error"], "unknown query: %s %s" % (st, body))
        st, body = post(base + "/api/label/answer" + t, {"labeler": "x", "query": "happy_featurized/1", "choice": "C"})
        check(st == 400 and "choice" in body["error"], "bad choice: %s %s" % (st, body))
        st, body = post(base + "/api/label/answer" + t, {"labeler": "<script>", "query": "q", "choice": "A"})
        check(st == 400 and "labeler" in body["error"], "bad labeler: %s %s" % (st, body))
        st, body = post(base + "/api/label/undo" + t, {"labeler": "nobody"})
        check(st == 409, "undo with no answer: %s" % st)
        st, body = post(base + "/api/label/release" + t, {"labeler": "nobody"})
        check(st == 200 and body.get("released"), "release: %s %s" % (st, body))
        st, body = post(base + "/api/label/release", {"labeler": "nobody"})
        check(st == 401, "release without token: %s" % st)
        secret = os.path.join(run, "manifest.json")
        for path in ["/videos/../manifest.json", "/videos/..%2Fmanifest.json", "/videos/%2e%2e/manifest.json",
                     "/videos/" + secret, "/videos/label_videos/../../../etc/passwd",
                     "/videos/label_videos/happy_featurized/0000000000000000.mp4"]:
            st, body = get(base + path + t)
            check(st in (400, 403, 404) and b"stylecost.run" not in body and b"root:" not in body,
                  "%s served: %s" % (path, st))
        st, body = get(base + "/api/label/next" + t + "&labeler=alice")
        check(st == 200, "next with token: %s" % st)
    finally:
        srv.kill()
    test_other_pages()
    print("bad_requests: ok")


def raw(port, text, timeout=10):
    """Sends a raw HTTP request; returns (status, headers text, body)."""
    with socket.create_connection(("127.0.0.1", port), timeout=timeout) as c:
        c.sendall(text if isinstance(text, bytes) else text.encode())
        data = b""
        while True:
            chunk = c.recv(65536)
            if not chunk:
                break
            data += chunk
    head, _, body = data.partition(b"\r\n\r\n")
    return int(head.split()[1]), head.decode(errors="replace"), body


def test_other_pages():
    """On the default loopback bind: a token is needed (kept in a cookie after the first visit),
    a foreign Host is refused (DNS rebinding), a cross-site or non-JSON POST is refused, an
    answer counts only from the labeler holding the query, and slow clients starve nobody."""
    run = os.path.join(ARGS.work, "other_pages")
    shutil.rmtree(run, ignore_errors=True)
    srv = Label(label_cmd(run, True), "labeling page: ")
    try:
        check("token=" in srv.url, "a loopback bind printed no token: %s" % srv.url)
        port = int(srv.base().rsplit(":", 1)[1])
        tok = srv.token()
        st, _ = get(srv.base() + "/api/label/next?labeler=alice")
        check(st == 401, "loopback without token: %s" % st)
        body = json.dumps({"labeler": "x", "query": "happy_featurized/1", "choice": "A"})
        # A cross-site form post (text/plain, foreign Origin), with or without the token.
        for path in ("/api/label/answer", "/api/label/answer?token=" + tok):
            st, _, _ = raw(port, "POST %s HTTP/1.1\r\nHost: 127.0.0.1:%d\r\nOrigin: http://evil.example\r\n"
                           "Content-Type: text/plain\r\nContent-Length: %d\r\nConnection: close\r\n\r\n%s"
                           % (path, port, len(body), body))
            check(st in (401, 403), "cross-site POST %s: %s" % (path, st))
        st, _, _ = raw(port, "POST /api/label/answer?token=%s HTTP/1.1\r\nHost: 127.0.0.1:%d\r\n"
                       "Content-Type: text/plain\r\nContent-Length: %d\r\nConnection: close\r\n\r\n%s"
                       % (tok, port, len(body), body))
        check(st == 415, "a text/plain POST with the token: %s" % st)
        # DNS rebinding: a foreign Host, even with the token.
        st, _, _ = raw(port, "GET /api/label/next?labeler=alice&token=%s HTTP/1.1\r\nHost: evil.example:%d\r\n"
                       "Connection: close\r\n\r\n" % (tok, port))
        check(st == 403, "foreign Host: %s" % st)
        # Invalid UTF-8 in the Host (quoted in the error): 403, not a 500 (found by tools/fuzz/fuzz.sh).
        st, _, _ = raw(port, b"GET /api/label/next?labeler=alice&token=" + tok.encode() +
                       b" HTTP/1.1\r\nHost: 127.0.0.\xcf\xc5\xbf\r\nConnection: close\r\n\r\n")
        check(st == 403, "Host with invalid UTF-8: %s" % st)
        st, _, _ = raw(port, "GET /api/label/next?labeler=alice&token=%s HTTP/1.1\r\nHost: localhost:%d\r\n"
                       "Connection: close\r\n\r\n" % (tok, port))
        check(st == 200, "Host localhost: %s" % st)
        # The first visit with the token sets a cookie; with it, no token is needed.
        st, head, _ = raw(port, "GET /label?token=%s HTTP/1.1\r\nHost: 127.0.0.1:%d\r\nConnection: close\r\n\r\n"
                          % (tok, port))
        m = re.search(r"Set-Cookie: ([^=]+)=([0-9a-f]+);[^\r]*HttpOnly; SameSite=Strict", head)
        check(st == 200 and m and m.group(2) == tok, "no token cookie: %s" % head)
        st, _, _ = raw(port, "GET /api/label/next?labeler=alice HTTP/1.1\r\nHost: 127.0.0.1:%d\r\n"
                       "Cookie: %s=%s\r\nConnection: close\r\n\r\n" % (port, m.group(1), tok))
        check(st == 200, "cookie instead of the token: %s" % st)
        # Leases: bob cannot answer the query alice holds; alice can.
        q = None
        deadline = time.time() + 120
        while q is None and time.time() < deadline:
            st, b = get(srv.api("/api/label/next?labeler=alice"))
            q = json.loads(b)["query"]
            if q is None:
                time.sleep(0.2)
        check(q, "no query published")
        st, b = post(srv.api("/api/label/answer"), {"labeler": "bob", "query": q["id"], "choice": "A"})
        check(st == 409 and "not shown to bob" in b["error"], "bob answered alice's query: %s %s" % (st, b))
        st, b = post(srv.api("/api/label/answer"), {"labeler": "alice", "query": q["id"], "choice": "A"})
        check(st == 200, "alice's answer: %s %s" % (st, b))
        # 20 slow clients (half-sent requests) must not delay a normal request.
        slow = []
        for _ in range(20):
            c = socket.create_connection(("127.0.0.1", port), timeout=10)
            c.sendall(b"GET /api/label/next?labeler=slow HTTP/1.1\r\nHost: 127.0.0.1\r\n")
            slow.append(c)
        time.sleep(0.3)
        times = []
        for _ in range(5):
            t0 = time.perf_counter()
            st, _ = get(srv.api("/api/label/next?labeler=carol"))
            times.append(time.perf_counter() - t0)
            check(st == 200, "next beside slow clients: %s" % st)
        for c in slow:
            c.close()
        times.sort()
        print("other_pages: a request beside 20 slow clients took %.1f ms (median of 5, worst %.1f ms)"
              % (1e3 * times[2], 1e3 * times[-1]))
        # Blocked, each took ~10 s (the defect); the median keeps one scheduler hiccup from failing CI.
        check(times[2] < 0.5, "a request beside 20 slow clients took %.3f s (median of 5)" % times[2])
    finally:
        srv.kill()


def main():
    global ARGS
    ap = argparse.ArgumentParser()
    ap.add_argument("--stylecost", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("test", choices=["labeling", "study", "bad_requests"])
    ARGS = ap.parse_args()
    os.makedirs(ARGS.work, exist_ok=True)
    os.environ.pop("DISPLAY", None)
    {"labeling": test_labeling, "study": test_study, "bad_requests": test_bad_requests}[ARGS.test]()
    return 0


if __name__ == "__main__":
    sys.exit(main())
