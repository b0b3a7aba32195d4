#!/usr/bin/python3
"""Hand edits of a run directory's JSON files, then a resume: is every outcome exit 0 (the run
resumes, re-learning what it cannot read) or exit 2 (naming the file), never exit 3?

Usage: tools/fuzz/edit_run_files.py [--stylecost BIN] [--experiment FILE] [--work DIR]

Makes one complete run of the experiment (default tests/data/repro2/tiny.yaml), then for each of
its JSON files (manifest, metrics, stats, learning results and timings, cost files) and each
mutation (the root made [] or 1; each of its first 12 top-level fields made a number, text, a
list, null or an object, or deleted) resumes a copy with `stylecost run`. Prints every exit
other than 0 and 2 and a count by exit code; exits 1 if there was one.
Measured (2 cores): 306 edits in ~15 min; before the fix 20 were exit 3, now 0.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FILES = ["manifest.json", "metrics.json", "stats.json", "learning/sad_featurized.json",
         "learning/sad_featurized.timing.json", "costs/sad_featurized.cost.json"]


def mutations(j):
    yield "root=[]", []
    yield "root=1", 1
    if isinstance(j, dict):
        for k in list(j)[:12]:
            for name, v in (("num", 7), ("str", "x"), ("arr", [1]), ("null", None),
                            ("obj", {"a": 1})):
                jj = dict(j)
                jj[k] = v
                yield "%s=%s" % (k, name), jj
            jj = dict(j)
            del jj[k]
            yield "del " + k, jj


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--stylecost", default=os.path.join(ROOT, "build/tools/stylecost"))
    ap.add_argument("--experiment", default=os.path.join(ROOT, "tests/data/repro2/tiny.yaml"))
    ap.add_argument("--work", default="")
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp(prefix="stylecost_edits_")
    base = os.path.join(work, "base")
    shutil.rmtree(base, ignore_errors=True)
    p = subprocess.run([a.stylecost, "run", a.experiment, "-o", base, "-q"], capture_output=True,
                       text=True)
    if p.returncode != 0:
        sys.exit("the base run failed: " + p.stderr[-500:])
    counts, bad, n = {}, 0, 0
    for f in FILES:
        path = os.path.join(base, f)
        if not os.path.isfile(path):
            continue
        with open(path) as fh:
            j = json.load(fh)
        for name, m in mutations(j):
            d = os.path.join(work, "case")
            shutil.rmtree(d, ignore_errors=True)
            shutil.copytree(base, d)
            with open(os.path.join(d, f), "w") as fh:
                fh.write(json.dumps(m))
            r = subprocess.run([a.stylecost, "run", a.experiment, "-o", d, "-q"],
                               capture_output=True, text=True, timeout=300)
            n += 1
            counts[r.returncode] = counts.get(r.returncode, 0) + 1
            if r.returncode not in (0, 2):
                bad += 1
                print("exit %d  %s %s: %s" % (r.returncode, f, name,
                                              (r.stderr or r.stdout).strip()[-200:]), flush=True)
            if n % 25 == 0:
                print("[%d edits]" % n, file=sys.stderr, flush=True)
    print("%d edits: %s" % (n, ", ".join("exit %d: %d" % kv for kv in sorted(counts.items()))))
    if not a.work:
        shutil.rmtree(work)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
