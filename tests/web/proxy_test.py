#!/usr/bin/python3
"""The study behind the shipped reverse proxy (tools/deploy/nginx-stylecost.conf), on loopback
with TLS (issue 28), on a copy of the labeling test's run:

- the shipped nginx file, with only its names, ports and certificate paths replaced, in front of
  `stylecost study RUN --public-url https://study.test:PORT` (a self-signed certificate);
- participants need no token through it; the operator's dashboard is refused through it and
  needs the token on loopback; plain HTTP redirects to HTTPS; a client hammering the server is
  rate limited (429, Retry-After) while others are served;
- a participant in headless Chromium through the proxy: entry link with Prolific's ids, consent,
  comprehension, a page whose clips play, an answer;
- load: N participants at once (default 60), each from its own loopback address, fetching their
  clips and answering at human-like pauses; the server is killed (SIGKILL) and restarted
  mid-study, and the participants retry what failed meanwhile. Checked: no request fails outside
  the restart, every acknowledged answer is in the database afterwards, every participant
  finishes exactly once with every page answered. The page and answer latencies (median, p99)
  go to --report (JSON), with the restart's window left out.

Usage: proxy_test.py --stylecost BIN --work DIR [--participants 60] [--report FILE] [--no-kill]
"""
import argparse
import atexit
import http.client
import json
import os
import random
import shutil
import signal
import socket
import ssl
import subprocess
import threading
import time

from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

import web_test
from web_test import Label, check, db, fill_study1

HERE = os.path.dirname(os.path.abspath(__file__))
CONF = os.path.join(HERE, "..", "..", "tools", "deploy", "nginx-stylecost.conf")
HOST = "study.test"


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    p = s.getsockname()[1]
    s.close()
    return p


def nginx_conf(work, https, http_port, upstream):
    key, crt = os.path.join(work, "key.pem"), os.path.join(work, "cert.pem")
    subprocess.run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", key, "-out", crt,
                    "-days", "2", "-subj", "/CN=" + HOST], check=True, capture_output=True)
    site = open(CONF).read()
    for a, b in [("study.example.org", HOST),
                 ("/etc/letsencrypt/live/%s/fullchain.pem" % HOST, crt),
                 ("/etc/letsencrypt/live/%s/privkey.pem" % HOST, key),
                 ("listen [::]:80;", ""), ("listen [::]:443 ssl http2;", ""),
                 ("listen 80;", "listen 127.0.0.1:%d;" % http_port),
                 ("listen 443 ssl http2;", "listen 127.0.0.1:%d ssl http2;" % https),
                 ("127.0.0.1:8080", "127.0.0.1:%d" % upstream)]:
        check(a in site or a.startswith("/etc"), "the shipped config lacks %r" % a)
        site = site.replace(a, b)
    check("/etc/letsencrypt" not in site, "certificate paths not replaced")
    open(os.path.join(work, "stylecost.conf"), "w").write(site)
    os.makedirs(os.path.join(work, "tmp"), exist_ok=True)
    main = """%s
worker_processes 2;
pid %s/nginx.pid;
error_log %s/error.log;
events { worker_connections 4096; }
http {
  access_log %s/access.log;
  client_body_temp_path %s/tmp/body;
  proxy_temp_path %s/tmp/proxy;
  fastcgi_temp_path %s/tmp/fastcgi;
  uwsgi_temp_path %s/tmp/uwsgi;
  scgi_temp_path %s/tmp/scgi;
  include /etc/nginx/mime.types;
  include %s/stylecost.conf;
}
""" % ((("user root;" if os.geteuid() == 0 else ""),) + (work,) * 9)
    path = os.path.join(work, "nginx.conf")
    open(path, "w").write(main)
    return path


class Client:
    """HTTPS to the proxy from one loopback address, as a participant's browser."""
    ctx = ssl._create_unverified_context()

    def __init__(self, port, source):
        self.port, self.source, self.c = port, source, None

    def request(self, method, path, body=None, headers=None):
        h = {"Host": "%s:%d" % (HOST, self.port)}
        h.update(headers or {})
        if body is not None:
            h["Content-Type"] = "application/json"
            h["Origin"] = "https://%s:%d" % (HOST, self.port)
        for attempt in range(2):  # a kept-alive connection the proxy closed: once more
            if self.c is None:
                self.c = http.client.HTTPSConnection("127.0.0.1", self.port, context=self.ctx, timeout=30,
                                                     source_address=(self.source, 0))
            try:
                self.c.request(method, path, None if body is None else json.dumps(body), h)
                r = self.c.getresponse()
                data = r.read()
                return r.status, data, dict(r.getheaders())
            except (http.client.HTTPException, OSError):
                self.c.close()
                self.c = None
                if attempt:
                    raise
        raise AssertionError("unreachable")


class AlreadyAnswered(Exception):
    pass


def participant(k, port, stats, restart, lock):
    """One participant through the whole study; retries what fails while the server restarts."""
    cl = Client(port, "127.0.0.%d" % (10 + k))
    rng = random.Random(k)

    def call(kind, method, path, body=None):
        while True:
            t0 = time.perf_counter()
            try:
                st, data, _ = cl.request(method, path, body)
            except (OSError, http.client.HTTPException):
                st, data = -1, b""
            ms = 1000 * (time.perf_counter() - t0)
            with lock:
                during = restart["down"] or time.time() - restart["up_at"] < 2.0
            if st == 200:
                if not during:
                    with lock:
                        stats["latency"].setdefault(kind, []).append(ms)
                return json.loads(data) if path.startswith("/api/") else data
            if st == 409 and b"already answered" in data:
                raise AlreadyAnswered()
            if not during:
                with lock:
                    stats["errors"].append((k, kind, st, data[:200]))
                raise AssertionError("participant %d: %s %s: %s %s" % (k, method, path, st, data[:200]))
            with lock:
                stats["retried"] += 1
            time.sleep(0.3)

    call("page", "GET", "/study?s=1&PROLIFIC_PID=pid%03d" % k)
    call("page", "GET", "/api/study/config?s=1")
    s = call("answer", "POST", "/api/study/start", {"study": 1, "entry": {"PROLIFIC_PID": "pid%03d" % k}})
    pid = s["participant"]
    s = call("answer", "POST", "/api/study/comprehension", {"participant": pid, "answers": [1]})
    acknowledged = 0
    while s["stage"] == "pages":
        p = s["page"]
        n = len(p["videos"])
        for v in p["videos"]:
            call("video", "GET", "/videos/" + v)
        time.sleep(2.6 + rng.uniform(0, 1.2))  # watching (3 s clips) and answering
        if p["kind"] == "catch_identical":
            a = {"same": True}
        elif p["kind"] == "catch_instructed":
            a = {"choice": int(p["question"].split("Robot ")[1][0]) - 1}
        else:
            a = {"free": ["looks fine"] * n, "ratings": [{st: rng.randint(1, 7) for st in p["styles"]}] * n,
                 "choice": rng.randrange(n)}
        body = {"participant": pid, "page": s["page_index"], "answer": a,
                "viewing": {"plays": [1] * n, "replays": 0, "ms": 3000}}
        try:
            s = call("answer", "POST", "/api/study/answer", body)
        except AlreadyAnswered:  # committed before the kill, its reply lost: the state says so
            s = call("answer", "GET", "/api/study/state?participant=" + pid)
        acknowledged += 1
    with lock:
        stats["done"][pid] = (k, acknowledged, s["code"])


def pct(v, q):
    v = sorted(v)
    return v[min(len(v) - 1, int(round(q * (len(v) - 1))))] if v else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--stylecost", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--participants", type=int, default=60)
    ap.add_argument("--report", default="")
    ap.add_argument("--no-kill", action="store_true")
    args = ap.parse_args()
    web_test.ARGS = args
    src = os.path.join(args.work, "labeling")
    check(os.path.exists(os.path.join(src, "manifest.json")), "needs the labeling test's run")
    work = os.path.abspath(os.path.join(args.work, "proxy"))
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    run = os.path.join(work, "run")
    shutil.copytree(src, run, ignore=shutil.ignore_patterns("people.sqlite*", ".stylecost.lock"))
    online = os.path.join(work, "online.yaml")
    open(online, "w").write("""platform: prolific
completion_code: CPROXY
comprehension:
  - {question: "What will you judge?", choices: ["The robot's colour", "How the motion looks"], answer: 1}
catch_trials:
  - {kind: identical}
""")
    https, http_port, up = free_port(), free_port(), free_port()
    conf = nginx_conf(work, https, http_port, up)
    nginx = subprocess.Popen(["nginx", "-p", work, "-c", conf, "-g", "daemon off;"], stderr=subprocess.PIPE,
                             text=True, start_new_session=True)
    atexit.register(lambda: os.killpg(nginx.pid, signal.SIGKILL) if nginx.poll() is None else None)
    cmd = [args.stylecost, "study", run, "--online", online, "--port", str(up),
           "--public-url", "https://%s:%d" % (HOST, https)]
    srv = Label(cmd, "Study 1: ")
    servers = [srv]
    atexit.register(lambda: [s.kill() for s in servers])
    time.sleep(0.3)
    check(nginx.poll() is None, "nginx did not start: %s" % (nginx.stderr.read() if nginx.poll() is not None else ""))

    c = Client(https, "127.0.0.2")
    st, body, _ = c.request("GET", "/study?s=1&PROLIFIC_PID=x")
    check(st == 200 and b"Robot motion study" in body, "the study page through the proxy, no token: %d" % st)
    st, _, hdrs = c.request("GET", "/")
    check(st == 302 and {k.lower(): v for k, v in hdrs.items()}.get("location") == "/study",
          "the bare address redirects to the study page, no token: %d %s" % (st, hdrs))
    st, _, _ = c.request("GET", "/dashboard")
    check(st == 403, "dashboard through the proxy: %d" % st)
    st, _, _ = c.request("GET", "/api/study/dashboard?token=" + srv.token())
    check(st == 403, "dashboard API through the proxy, even with the token: %d" % st)
    local = http.client.HTTPConnection("127.0.0.1", up, timeout=10)
    local.request("GET", "/api/study/dashboard")
    check(local.getresponse().status == 401, "the dashboard on loopback without the token")
    local.close()
    local = http.client.HTTPConnection("127.0.0.1", up, timeout=10)
    local.request("GET", "/api/study/dashboard?token=" + srv.token())
    r = local.getresponse()
    check(r.status == 200 and "studies" in json.loads(r.read()), "the dashboard with the token")
    plain = http.client.HTTPConnection("127.0.0.1", http_port, timeout=10)
    plain.request("GET", "/study?s=1", headers={"Host": HOST})
    r = plain.getresponse()
    check(r.status == 301 and r.getheader("Location").startswith("https://"), "HTTP redirect: %d" % r.status)
    st, body, _ = c.request("POST", "/api/study/start", {"study": 1})
    check(st == 400 and b"PROLIFIC_PID" in body, "start without the platform id: %d %s" % (st, body))

    # Clips answer range requests through the proxy, with their validators.
    st, body, _ = c.request("POST", "/api/study/start", {"study": 1, "entry": {"PROLIFIC_PID": "rangeprobe"}})
    s = json.loads(c.request("POST", "/api/study/comprehension",
                             {"participant": json.loads(body)["participant"], "answers": [1]})[1])
    st, body, h = c.request("GET", "/videos/" + s["page"]["videos"][0], headers={"Range": "bytes=0-99"})
    check(st == 206 and len(body) == 100 and h.get("Content-Range", "").startswith("bytes 0-99/") and h.get("ETag"),
          "range request through the proxy: %d %s" % (st, h))

    # The server's own per-client limit (behind the proxy's): one client hammering gets 429 with
    # Retry-After; another client is served meanwhile.
    codes, retry = [], None
    hammer = Client(https, "127.0.0.3")
    for _ in range(150):
        st, _, h = hammer.request("GET", "/api/study/config?s=1")
        codes.append(st)
        retry = retry or h.get("Retry-After")
    check(429 in codes and retry, "no 429 for a client hammering: %s" % sorted(set(codes)))
    st, _, _ = Client(https, "127.0.0.4").request("GET", "/api/study/config?s=1")
    check(st == 200, "another client was limited too: %d" % st)

    # A participant in Chromium through the proxy.
    d = web_test.browser_with(["--ignore-certificate-errors", "--host-resolver-rules=MAP %s 127.0.0.1" % HOST])
    try:
        d.get("https://%s:%d/study?s=1&PROLIFIC_PID=browser1&STUDY_ID=s&SESSION_ID=t" % (HOST, https))
        WebDriverWait(d, 30).until(lambda d: d.find_elements(By.ID, "start"))
        d.find_element(By.ID, "start").click()
        WebDriverWait(d, 20).until(lambda d: d.find_elements(By.CSS_SELECTOR, "input[name='cq-0']"))
        d.find_element(By.CSS_SELECTOR, "input[name='cq-0'][value='1']").click()
        d.find_element(By.ID, "next").click()
        WebDriverWait(d, 30).until(lambda d: d.find_elements(By.ID, "answers") and d.execute_script(
            "return [...document.querySelectorAll('video')].every(v => v.readyState >= 2 && v.videoWidth > 0)"))
        WebDriverWait(d, 60, 0.2).until(lambda d: d.execute_script("return !document.getElementById('answers').disabled"))
        with db(run) as con:
            plan = json.loads(con.execute("SELECT plan FROM participants WHERE external_id = 'browser1'").fetchone()[0])
        styles = json.load(open(os.path.join(run, "manifest.json")))["config"]["styles"]
        fill_study1(d, plan[0], [x["name"] for x in styles])
        d.find_element(By.ID, "next").click()
        WebDriverWait(d, 20).until(lambda d: d.find_element(By.ID, "progress").text.startswith("page 2"))
    finally:
        d.quit()

    # Load, with a kill and restart of the server mid-study.
    stats = {"latency": {}, "errors": [], "retried": 0, "done": {}}
    restart = {"down": False, "up_at": 0.0}
    lock = threading.Lock()
    failures = []

    def run_one(k):
        try:
            participant(k, https, stats, restart, lock)
        except Exception as e:  # noqa: BLE001 (collected, then failed below)
            failures.append(repr(e))
    threads = [threading.Thread(target=run_one, args=(k,), daemon=True) for k in range(args.participants)]
    t0 = time.time()
    for t in threads:
        t.start()
    if not args.no_kill:
        time.sleep(7)
        with db(run) as con:
            before = con.execute("SELECT COUNT(*) FROM study_answers").fetchone()[0]
        with lock:
            restart["down"] = True
        srv.kill()
        srv = Label(cmd, "Study 1: ")
        servers.append(srv)
        with lock:
            restart["down"] = False
            restart["up_at"] = time.time()
    for t in threads:
        t.join(180)
    wall = time.time() - t0
    check(not failures, "participants failed: %s" % failures[:5])
    check(not stats["errors"], "errors outside the restart: %s" % stats["errors"][:5])
    check(len(stats["done"]) == args.participants, "finished: %d of %d" % (len(stats["done"]), args.participants))
    with db(run) as con:
        rows = {r[0]: r for r in con.execute(
            "SELECT p.id, p.external_id, p.code, COUNT(a.page), json_array_length(p.plan) FROM participants p "
            "LEFT JOIN study_answers a ON a.participant = p.id WHERE p.external_id LIKE 'pid%' GROUP BY p.id")}
    check(len(rows) == args.participants, "participants in the database: %d" % len(rows))
    for pid, (k, acknowledged, code) in stats["done"].items():
        _, ext, dbcode, answered, pages = rows[pid]
        check(answered == pages and acknowledged == pages and dbcode == code == "CPROXY",
              "participant %s: %d of %d answers stored, %d acknowledged, code %s" % (ext, answered, pages, acknowledged, dbcode))
    lat = stats["latency"]
    page = lat.get("page", []) + lat.get("answer", [])
    summary = {"participants": args.participants, "wall_s": round(wall, 1), "killed_and_restarted": not args.no_kill,
               "answers_before_kill": None if args.no_kill else before, "retried_during_restart": stats["retried"],
               "errors": len(stats["errors"]),
               "page_and_answer_ms": {"n": len(page), "median": pct(page, 0.5), "p99": pct(page, 0.99),
                                      "max": max(page) if page else None},
               "video_ms": {"n": len(lat.get("video", [])), "median": pct(lat.get("video", []), 0.5),
                            "p99": pct(lat.get("video", []), 0.99)}}
    if args.report:
        open(args.report, "w").write(json.dumps(summary, indent=1) + "\n")
    print("proxy: ok %s" % json.dumps(summary))
    srv.kill()


if __name__ == "__main__":
    main()
