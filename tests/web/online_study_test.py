#!/usr/bin/python3
"""A crowd participant's whole flow in headless Chromium (issue 28), on a copy of the labeling
test's run with `stylecost study RUN --online FILE` (the Prolific preset):

entry link with Prolific's ids -> consent -> instructions and the comprehension check (one wrong
try, then right) -> Study 1 pages with two catch trials and a repeated page, each page's answers
open only once its clips played to their end -> the finish page redirects to the completion URL
with the code (a local server stands in for Prolific). A second entry with the same id, from a
fresh browser, resumes (the finish again, the same code), never a second participant. A second
participant, by HTTP, fails both checks and is screened out with the screen-out code. --export:
ids, checks and the exclusion in the CSVs; the excluded participant is not in the analysis.
Also: a bad --online file is exit 2 naming FILE:LINE and the field.

Usage: online_study_test.py --stylecost BIN --work DIR
"""
import argparse
import atexit
import csv
import http.server
import json
import os
import shutil
import subprocess
import threading
import time
import urllib.request

from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

import web_test
from web_test import Label, browser, check, db, fill_study1

PID = "5f0c1e2d3b4a596877665544"


class Platform(http.server.BaseHTTPRequestHandler):
    """Stands in for Prolific's completion page: records each request's path."""
    seen = []

    def do_GET(self):
        Platform.seen.append(self.path)
        self.send_response(200)
        self.send_header("Content-Type", "text/html")
        self.end_headers()
        self.wfile.write(b"<html><body id='platform'>completed</body></html>")

    def log_message(self, *a):
        pass


def online_file(work, port, styles):
    path = os.path.join(work, "online.yaml")
    with open(path, "w") as f:
        f.write("""platform: prolific
completion_code: CTEST1
screenout_code: STEST1
completion_url: http://127.0.0.1:%d/prolific/complete?cc={code}&pid={PROLIFIC_PID}
screenout_url: http://127.0.0.1:%d/prolific/screened?cc={code}
comprehension:
  - {question: "What will you judge?", choices: ["The robot's colour", "How the motion looks"], answer: 1}
catch_trials:
  - {kind: identical}
  - {kind: instructed, style: %s, cost: featurized, choose: 2}
repeats: 1
""" % (port, port, styles[0]))
    return path


def labeling_quota(args, port):
    """Crowd labelers (online.labels_per_person 4, two batches of 4): each gets the completion
    code after their 4th committed answer, no more queries and no undo; the run completes."""
    src = open(web_test.EXPERIMENT).read().replace("labels: 12", "labels: 8").replace("video: fast", "video: off")
    src += ("online:\n  platform: prolific\n  completion_code: LCODE1\n  labels_per_person: 4\n"
            "  completion_url: http://127.0.0.1:%d/prolific/complete?cc={code}\n" % port)
    cfg = os.path.join(args.work, "crowd_labels.yaml")
    open(cfg, "w").write(src)
    run = os.path.join(args.work, "crowd_labels")
    shutil.rmtree(run, ignore_errors=True)
    srv = Label([args.stylecost, "label", cfg, "-o", run, "--port", "0", "-j", "1", "--fresh",
                 "--undo-window", "0.2"], "labeling page: ")
    atexit.register(srv.kill)

    def state(who):
        st, body = web_test.get(srv.api("/api/label/next?labeler=" + who))
        check(st == 200, "next: %d %s" % (st, body))
        return json.loads(body)
    for who in ("pidA", "pidB"):
        for k in range(4):
            deadline = time.time() + 120
            s = state(who)
            while s["query"] is None and time.time() < deadline:
                time.sleep(0.3)
                s = state(who)
            check(s["query"] is not None and s["code"] is None, "%s query %d: %s" % (who, k, s))
            st, r = web_test.post(srv.api("/api/label/answer"), {"labeler": who, "query": s["query"]["id"], "choice": "A"})
            check(st == 200, "answer: %d %s" % (st, r))
        check(r["code"] == "LCODE1" and r["query"] is None and "cc=LCODE1" in r["redirect"], "%s done: %s" % (who, r))
        st, r = web_test.post(srv.api("/api/label/undo"), {"labeler": who})
        check(st == 409 and "finished" in r["error"], "undo after the code: %d %s" % (st, r))
    srv.wait(180)
    with db(run) as c:
        rows = dict(c.execute("SELECT name, code FROM labelers").fetchall())
        per = dict(c.execute("SELECT labeler, COUNT(*) FROM answers WHERE undone IS NULL GROUP BY labeler").fetchall())
    check(rows == {"pidA": "LCODE1", "pidB": "LCODE1"} and per == {"pidA": 4, "pidB": 4}, "labelers %s %s" % (rows, per))


def wait_page(d, k, n):
    WebDriverWait(d, 30).until(lambda d: d.find_elements(By.ID, "next") and
                               d.find_element(By.ID, "progress").text == "page %d of %d" % (k + 1, n))
    WebDriverWait(d, 60, 0.2).until(lambda d: d.execute_script(
        "return !document.getElementById('answers').disabled"))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--stylecost", required=True)
    ap.add_argument("--work", required=True)
    args = ap.parse_args()
    web_test.ARGS = args
    src = os.path.join(args.work, "labeling")
    check(os.path.exists(os.path.join(src, "manifest.json")), "needs the labeling test's run")
    run = os.path.join(args.work, "online_run")
    shutil.rmtree(run, ignore_errors=True)
    shutil.copytree(src, run, ignore=shutil.ignore_patterns("people.sqlite*", ".stylecost.lock"))
    styles = [s["name"] for s in json.load(open(os.path.join(run, "manifest.json")))["config"]["styles"]]

    platform = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Platform)
    threading.Thread(target=platform.serve_forever, daemon=True).start()
    port = platform.server_address[1]
    cfg = online_file(args.work, port, styles)

    # A bad file: exit 2, FILE:LINE: field.
    bad = os.path.join(args.work, "online_bad.yaml")
    open(bad, "w").write("platform: prolific\ncompletion_code: X\ncatch_trials:\n  - {kind: identical, cost: gp}\n")
    r = subprocess.run([args.stylecost, "study", run, "--online", bad, "--export"], capture_output=True, text=True)
    check(r.returncode == 2 and "online_bad.yaml:4: online.catch_trials[0].cost: 'gp'" in r.stderr,
          "bad --online file: %d %s" % (r.returncode, r.stderr))

    srv = Label([args.stylecost, "study", run, "--online", cfg, "--port", "0"], "Study 1: ")
    atexit.register(srv.kill)  # also when a check fails: the run's lock goes with the server
    deadline = time.time() + 10
    while time.time() < deadline and not any("entry link (prolific" in l for l in srv.lines):
        time.sleep(0.1)
    check(any("entry link (prolific" in l and "PROLIFIC_PID={{%PROLIFIC_PID%}}" in l for l in srv.lines),
          "no entry link printed: %s" % srv.lines)
    entry = "/study?s=1&PROLIFIC_PID=%s&STUDY_ID=st1&SESSION_ID=se1" % PID
    d = browser()
    try:
        d.get(srv.api(entry))
        WebDriverWait(d, 20).until(lambda d: d.find_elements(By.ID, "start"))
        d.find_element(By.ID, "start").click()
        # The instructions with the comprehension check: a wrong try, told so, then right.
        WebDriverWait(d, 20).until(lambda d: d.find_elements(By.CSS_SELECTOR, "input[name='cq-0']"))
        d.find_element(By.CSS_SELECTOR, "input[name='cq-0'][value='0']").click()
        d.find_element(By.ID, "next").click()
        WebDriverWait(d, 20).until(lambda d: d.find_elements(By.ID, "retry"))
        d.find_element(By.CSS_SELECTOR, "input[name='cq-0'][value='1']").click()
        d.find_element(By.ID, "next").click()
        WebDriverWait(d, 20).until(lambda d: d.find_elements(By.ID, "progress") and
                                   d.find_element(By.ID, "progress").text.startswith("page 1"))
        with db(run) as c:
            rows = [dict(x) for x in c.execute("SELECT * FROM participants")]
        check(len(rows) == 1 and rows[0]["external_id"] == PID, "participant row: %s" % rows)
        check(rows[0]["comprehension_tries"] == 2 and rows[0]["comprehension_passed"], "comprehension: %s" % rows[0])
        check(json.loads(rows[0]["entry"]) == {"PROLIFIC_PID": PID, "STUDY_ID": "st1", "SESSION_ID": "se1"},
              "entry stored: %s" % rows[0]["entry"])
        plan = json.loads(rows[0]["plan"])
        kinds = [p["kind"] for p in plan]
        check(kinds.count("catch_identical") == 1 and kinds.count("catch_instructed") == 1 and
              "repeat_of" in plan[-1], "plan kinds %s" % kinds)
        for k, page in enumerate(plan):
            if k == 0:  # before the clips have played, the answers are closed
                check(d.execute_script("return document.getElementById('answers').disabled"),
                      "answers open before the clips played")
            wait_page(d, k, len(plan))
            if page["kind"] == "catch_identical":
                check("same way" in d.find_element(By.ID, "content").text, "identical question")
                d.find_element(By.CSS_SELECTOR, "input[name='same'][value='yes']").click()
            elif page["kind"] == "catch_instructed":
                check("choose Robot %d" % (page["choose"] + 1) in d.find_element(By.ID, "content").text,
                      "instructed question")
                d.find_element(By.CSS_SELECTOR, "input[name='choice'][value='%d']" % page["choose"]).click()
            else:
                fill_study1(d, page, styles)
            d.find_element(By.ID, "next").click()
        WebDriverWait(d, 20).until(lambda d: Platform.seen)
        check(Platform.seen[0] == "/prolific/complete?cc=CTEST1&pid=" + PID, "redirect: %s" % Platform.seen)
        with db(run) as c:
            row = dict(c.execute("SELECT * FROM participants WHERE external_id = ?", (PID,)).fetchone())
            n = c.execute("SELECT COUNT(*) FROM study_answers WHERE participant = ?", (row["id"],)).fetchone()[0]
        check(row["code"] == "CTEST1" and row["outcome"] == "complete" and n == len(plan), "finished: %s" % row)
    finally:
        d.quit()

    # The same id again from another browser (no stored participant): resumed, never duplicated.
    d = browser()
    try:
        d.get(srv.api(entry))
        WebDriverWait(d, 20).until(lambda d: d.find_elements(By.ID, "start"))
        d.find_element(By.ID, "start").click()
        WebDriverWait(d, 20).until(lambda d: d.find_elements(By.ID, "code"))
        check(d.find_element(By.ID, "code").text == "CTEST1", "resumed code")
        with db(run) as c:
            check(c.execute("SELECT COUNT(*) FROM participants").fetchone()[0] == 1, "a second participant")
    finally:
        d.quit()

    # A participant failing both checks, by HTTP: screened out at the second one.
    def post(path, body):
        req = urllib.request.Request(srv.api(path), data=json.dumps(body).encode(),
                                     headers={"Content-Type": "application/json"})
        return json.load(urllib.request.urlopen(req, timeout=10))
    s = post("/api/study/start", {"study": 1, "entry": {"PROLIFIC_PID": "careless1"}})
    s = post("/api/study/comprehension", {"participant": s["participant"], "answers": [1]})
    while s["stage"] == "pages":
        p = s["page"]
        n = len(p["videos"])
        if p["kind"] == "catch_identical":
            a = {"same": False}
        elif p["kind"] == "catch_instructed":
            a = {"choice": 0 if "Robot 2" in p["question"] else 1}
        else:
            a = {"free": [""] * n, "ratings": [{st: 4 for st in p["styles"]}] * n, "choice": 0}
        time.sleep(2.6)  # the clips' duration (3 s) less 0.5 s: the page's minimum
        s = post("/api/study/answer", {"participant": s["participant"], "page": s["page_index"], "answer": a,
                                       "viewing": {"plays": [1] * n, "replays": 0, "ms": 2600}})
    check(s["outcome"] == "screened_out" and s["code"] == "STEST1" and "/prolific/screened?cc=STEST1" in s["redirect"],
          "screen-out: %s" % s)
    srv.kill()

    r = subprocess.run([args.stylecost, "study", run, "--online", cfg, "--export"], capture_output=True, text=True)
    check(r.returncode == 0 and "1 excluded" in r.stdout, "export: %s %s" % (r.stdout, r.stderr))
    parts = list(csv.DictReader(open(os.path.join(run, "human", "participants.csv"))))
    me = next(p for p in parts if p["external_id"] == PID)
    other = next(p for p in parts if p["external_id"] == "careless1")
    check(me["checks_passed"] == "2" and me["excluded"] == "0" and me["comprehension_tries"] == "2", "me: %s" % me)
    check(other["checks_failed"] == "2" and other["excluded"] == "1" and other["outcome"] == "screened_out",
          "other: %s" % other)
    ratings = list(csv.DictReader(open(os.path.join(run, "human", "study1_ratings.csv"))))
    check({r["participant"] for r in ratings} == {me["participant"]}, "analysis holds the included participant only")
    view = list(csv.DictReader(open(os.path.join(run, "human", "viewing.csv"))))
    mine = [v for v in view if v["participant"] == me["participant"]]
    check(len(mine) == len(plan) and all(int(v["min_plays"]) >= 1 and int(v["page_ms"]) >= 2500 for v in mine),
          "viewing rows: %s" % mine)
    retest = list(csv.DictReader(open(os.path.join(run, "human", "retest.csv"))))
    check(len(retest) == 1, "retest rows: %s" % retest)
    labeling_quota(args, port)
    platform.shutdown()
    print("online study: ok")


if __name__ == "__main__":
    main()
