#!/usr/bin/python3
"""Benchmark of the labeling server: request latency and how soon the next batch is ready.

Usage: bench_label.py [EXPERIMENT.yaml] [--stylecost BIN] [--json OUT] [-j N] [--seed S]

Runs `stylecost label EXPERIMENT` (default tests/web/tiny_human.yaml) into a temporary
directory and answers every query over HTTP as a scripted labeler (random A/B/tie), fetching
both videos of each query as the page does. Reports the median, 95th percentile and maximum
latency of each kind of request (measured at the client, on loopback), and, from the run's
database, the time from the last answer of each batch to the publication of the same job's next
batch (planning, execution in MuJoCo, fast-preset rendering and the undo window included).
"""
import argparse
import datetime
import json
import os
import random
import re
import shutil
import signal
import sqlite3
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def iso(t):
    return datetime.datetime.strptime(t, "%Y-%m-%dT%H:%M:%S.%fZ").replace(tzinfo=datetime.timezone.utc).timestamp()


def pct(v, q):
    v = sorted(v)
    return v[min(len(v) - 1, int(round(q * (len(v) - 1))))]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("experiment", nargs="?", default=os.path.join(ROOT, "tests", "web", "tiny_human.yaml"))
    ap.add_argument("--stylecost", default=os.path.join(ROOT, "build", "tools", "stylecost"))
    ap.add_argument("--json")
    ap.add_argument("-j", "--jobs", default="0")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    run = tempfile.mkdtemp(prefix="stylecost-bench-label-")
    p = subprocess.Popen([a.stylecost, "label", a.experiment, "-o", run, "--fresh", "--port", "0", "-j", a.jobs,
                          "--video", "off"], stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True,
                         start_new_session=True)
    url = None
    for line in p.stderr:
        m = re.search(r"labeling page: (http://\S+)", line)
        if m:
            url = m.group(1).rsplit("/label", 1)[0]
            tok = re.search(r"token=([0-9a-f]+)", m.group(1)).group(1)
            break
    if not url:
        print("bench_label: the server did not start", file=sys.stderr)
        return 2
    threading.Thread(target=lambda: [None for _ in p.stderr], daemon=True).start()
    rng = random.Random(a.seed)
    lat = {"next": [], "answer": [], "video": []}

    def timed(kind, req):
        # Every request carries the access token (the server asks for it on loopback too).
        if isinstance(req, str):
            req = urllib.request.Request(req)
        req.add_header("X-Stylecost-Token", tok)
        t = time.perf_counter()
        with urllib.request.urlopen(req, timeout=30) as r:
            body = r.read()
        lat[kind].append(1e3 * (time.perf_counter() - t))
        return body

    t0 = time.time()
    answered = 0
    while p.poll() is None:
        s = json.loads(timed("next", url + "/api/label/next?labeler=bench"))
        if s["done"]:
            break
        q = s["query"]
        if not q:
            time.sleep(0.05)
            continue
        for v in (q["video_a"], q["video_b"]):
            timed("video", url + "/videos/" + v)
        body = json.dumps({"labeler": "bench", "query": q["id"], "choice": rng.choice(["A", "B", "tie"])}).encode()
        timed("answer", urllib.request.Request(url + "/api/label/answer", data=body,
                                               headers={"Content-Type": "application/json"}))
        answered += 1
        print("\ranswered %d (%.0f s)" % (answered, time.time() - t0), end="", file=sys.stderr)
    print(file=sys.stderr)
    c = sqlite3.connect(os.path.join(run, "people.sqlite"))
    rows = c.execute("SELECT q.job, q.batch, q.published, a.time FROM queries q JOIN answers a ON a.query = q.id "
                     "AND a.undone IS NULL").fetchall()
    c.close()
    batches = {}
    for job, b, pub, ans in rows:
        e = batches.setdefault((job, b), {"published": iso(pub), "last_answer": 0})
        e["last_answer"] = max(e["last_answer"], iso(ans))
    ready = []
    for (job, b), e in sorted(batches.items()):
        if (job, b + 1) in batches:
            ready.append(batches[(job, b + 1)]["published"] - e["last_answer"])
    try:
        p.wait(600)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
    out = {"experiment": a.experiment, "answers": answered,
           "requests": {k: {"n": len(v), "median_ms": statistics.median(v), "p95_ms": pct(v, 0.95), "max_ms": max(v)}
                        for k, v in lat.items() if v},
           "next_batch_ready_s": {"n": len(ready), "median": statistics.median(ready) if ready else None,
                                  "max": max(ready) if ready else None, "all": ready},
           "run_exit": p.returncode}
    print("%-8s %6s %10s %8s %8s" % ("request", "n", "median ms", "p95 ms", "max ms"))
    for k, v in out["requests"].items():
        print("%-8s %6d %10.2f %8.2f %8.2f" % (k, v["n"], v["median_ms"], v["p95_ms"], v["max_ms"]))
    r = out["next_batch_ready_s"]
    if ready:
        print("next batch ready after the last answer: median %.2f s, max %.2f s over %d batches" % (
            r["median"], r["max"], r["n"]))
    if a.json:
        with open(a.json + ".partial", "w") as f:
            json.dump(out, f, indent=1)
        os.replace(a.json + ".partial", a.json)
    shutil.rmtree(run, ignore_errors=True)
    return 0 if p.returncode == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
