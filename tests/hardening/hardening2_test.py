#!/usr/bin/python3
"""Regression tests for issue 29's defects (the reproducers in tests/data/repro2, copied from
../shared/repro/hardening2), run as the command-line user would run them.

Usage: hardening2_test.py --stylecost BIN [--python-dir DIR] CASE
Cases: names, alias_bomb, sweep_linear, sweep_index, fs_errors, devices, edited_files,
       label_log, concurrency, lease, slowloris, python_api, messages
Each exits 0 when every property holds, else prints what broke and exits 1.
"""
import argparse
import json
import os
import random
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(os.path.dirname(HERE), "data", "repro2")
# The reproducers' tiny.yaml without plots or report (python3 and matplotlib take ~2 s of each
# run, and no case here checks them); main() writes it.
TINY = None
ARGS = None
FAILURES = []


def check(cond, msg):
    if not cond:
        FAILURES.append(msg)
        print("FAIL:", msg)
    return cond


def sc(*args, timeout=300, **kw):
    """Runs stylecost; returns (rc, stdout, stderr)."""
    p = subprocess.run([os.path.abspath(ARGS.stylecost)] + [str(a) for a in args], capture_output=True, text=True,
                       timeout=timeout, **kw)
    return p.returncode, p.stdout, p.stderr


def exit2(what, rc, err, *needles):
    """rc 2 and a message holding every needle (the place and the reason)."""
    check(rc == 2, "%s: expected exit 2, got %d (%s)" % (what, rc, err.strip()[:300]))
    for n in needles:
        check(n in err, "%s: the message should name %r: %s" % (what, n, err.strip()[:300]))
    check(len(err) < 2000, "%s: a %d-character message (input should be quoted short)" %
          (what, len(err)))


def tmp():
    d = tempfile.mkdtemp(prefix="stylecost_h2_")
    return d


def tiny_with(d, name, text_from, text_to):
    p = os.path.join(d, name)
    with open(TINY) as f:
        s = f.read()
    assert text_from in s
    with open(p, "w") as f:
        f.write(s.replace(text_from, text_to))
    return p


def labels_of(run_dir):
    lines = []
    ldir = os.path.join(run_dir, "labels")
    for f in sorted(os.listdir(ldir)) if os.path.isdir(ldir) else []:
        with open(os.path.join(ldir, f)) as fh:
            lines += [l for l in fh.read().splitlines() if l.strip()]
    return lines


# --- 1 and 3: names --------------------------------------------------------------------------
def case_names():
    d = tmp()
    for field, frm, to in [("name", "name: tiny", "name: " + "n" * 30000),
                           ("styles[0].name", "name: sad", "name: " + "s" * 30000)]:
        p = tiny_with(d, "long.yaml", frm, to)
        rc, _, err = sc("run", p, "--check")
        exit2("a 30,000-character " + field, rc, err, "long.yaml:", field + ": expected at most")
    with open(os.path.join(d, "tiny.yaml"), "w") as f:
        f.write(open(TINY).read())
    with open(os.path.join(d, "key.yaml"), "w") as f:
        f.write("base: tiny.yaml\ngrid:\n  ? " + "a" * 30000 + "\n  : [1]\n")
    rc, _, err = sc("sweep", os.path.join(d, "key.yaml"), "-o", os.path.join(d, "s1"))
    exit2("a 30,000-character sweep key", rc, err, "key.yaml:3", "at most 1000 characters")
    with open(os.path.join(d, "point.yaml"), "w") as f:
        f.write('base: tiny.yaml\nname_pattern: "' + "n" * 30000 + '{index}"\ngrid:\n  seed: [1]\n')
    rc, _, err = sc("sweep", os.path.join(d, "point.yaml"), "-o", os.path.join(d, "s2"))
    exit2("a 30,000-character point name", rc, err, "point.yaml:2", "name_pattern", "at most 200")
    # '..' and '.': refused before anything is written; another run in out/runs survives --fresh.
    keep = tiny_with(d, "keep.yaml", "name: tiny", "name: keepme")
    rc, _, err = sc("run", keep, "-q", cwd=d)
    check(rc == 0, "keepme: rc %d %s" % (rc, err[-300:]))
    for bad in ['".."', '"."']:
        p = tiny_with(d, "dot.yaml", "name: tiny", "name: " + bad)
        for extra in ([], ["--fresh"]):
            rc, _, err = sc("run", p, "-q", *extra, cwd=d)
            exit2("name " + bad, rc, err, "dot.yaml:2", "is not a usable directory name")
    check(os.path.isfile(os.path.join(d, "out", "runs", "keepme", "manifest.json")),
          "out/runs/keepme was deleted")
    with open(os.path.join(d, "dots.yaml"), "w") as f:
        f.write('base: tiny.yaml\nname_pattern: ".."\ngrid:\n  seed: [1]\n')
    rc, _, err = sc("sweep", os.path.join(d, "dots.yaml"), "-o", os.path.join(d, "s3"))
    exit2("name_pattern '..'", rc, err, "dots.yaml:2", "not a usable directory name")
    shutil.rmtree(d)


# --- 4: a YAML alias bomb --------------------------------------------------------------------
def case_alias_bomb():
    t0 = time.time()
    rc, _, err = sc("run", os.path.join(DATA, "alias_bomb_experiment.yaml"), "--check", timeout=60)
    exit2("alias bomb", rc, err, "alias_bomb_experiment.yaml:", "description", "values")
    print("alias bomb refused in %.2f s" % (time.time() - t0))


# --- 5: sweep expansion linear in the points -------------------------------------------------
def case_sweep_linear():
    # Relative, not absolute: 10x the points must take well under the 100x of quadratic growth
    # (measured before the fix: 400 -> 1,600 points 5.7 s -> 58 s, a ratio of 10 for 4x).
    # Memory likewise: the peak RSS may grow by the manifest's entries (2.8 KB a point: its
    # nlohmann::json copies), not by a resolved experiment per point as well (5.7 KB before).
    # 1,800 points apart: the peak RSS (~94 MB) varies by ~0.5 MB between runs, 0.3 KB a point
    # here (with 600 apart it was 1.7, and one run in ~10 went over the bound). Until the robot
    # hash was memoized each point loaded the robot in MuJoCo (an mjModel made and freed), and
    # glibc's heap grew with them by 1-19 KB a point from run to run (CI once failed at 4.2).
    d = tmp()
    times, rss = {}, {}
    for n in (200, 2000):
        f = os.path.join(d, "many%d.yaml" % n)
        with open(f, "w") as fh:
            fh.write("base: %s\ngrid:\n  seed: [%s]\n" % (TINY, ", ".join(str(i) for i in range(n))))
        t0 = time.time()
        p = subprocess.Popen([os.path.abspath(ARGS.stylecost), "sweep", f, "-o", os.path.join(d, "o%d" % n), "-q"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        err = p.stderr.read().decode(errors="replace")
        _, status, usage = os.wait4(p.pid, 0)
        rc = os.waitstatus_to_exitcode(status)
        times[n] = time.time() - t0
        rss[n] = usage.ru_maxrss  # KB
        check(rc == 0, "sweep of %d points: rc %d %s" % (n, rc, err[-300:]))
        with open(os.path.join(d, "o%d" % n, "sweep.json")) as fh:
            check(len(json.load(fh)["points"]) == n, "sweep.json of %d points" % n)
    ratio = times[2000] / max(times[200], 1e-3)
    print("expansion: 200 points %.2f s, 2000 points %.2f s (ratio %.1f; linear 10)" %
          (times[200], times[2000], ratio))
    check(ratio < 25, "10x the points took %.1fx the time: not linear" % ratio)
    per_point = (rss[2000] - rss[200]) / 1800.0
    print("peak memory: 200 points %d KB, 2000 points %d KB (%.2f KB a point)" % (rss[200], rss[2000], per_point))
    check(per_point < 4.0, "the peak memory grew by %.2f KB a point: an experiment per point is kept" % per_point)
    shutil.rmtree(d)


# --- 6: a huge list index in a sweep key -----------------------------------------------------
def case_sweep_index():
    d = tmp()
    shutil.copy(TINY, os.path.join(d, "quickstart.yaml"))
    os.makedirs(os.path.join(d, "sweeps"))
    shutil.copy(os.path.join(DATA, "sweep_huge_index.yaml"), os.path.join(d, "sweeps"))
    rc, _, err = sc("sweep", os.path.join(d, "sweeps", "sweep_huge_index.yaml"), "-o",
                    os.path.join(d, "o"))
    exit2("styles[99999999999999999999]", rc, err, "sweep_huge_index.yaml:7",
          "styles[99999999999999999999].labels")
    shutil.rmtree(d)


# --- 6: file-system errors -------------------------------------------------------------------
def case_fs_errors():
    d = tmp()
    for args in (["plan", "carry", "-o", "/etc/passwd/x"], ["run", TINY, "-o", "/etc/passwd/x", "-q"],
                 ["sweep", os.path.join(DATA, "sweep_one_point.yaml"), "-o", "/etc/passwd/x", "-q"]):
        rc, _, err = sc(*args)
        exit2(" ".join(args[:1]) + " -o under a file", rc, err, "/etc/passwd/x",
              "cannot create the directory: Not a directory")
    # A run directory that is a file, and a run whose labels/ is a file.
    f = os.path.join(d, "afile")
    open(f, "w").write("x")
    rc, _, err = sc("run", TINY, "-o", f, "-q")
    exit2("run -o FILE", rc, err, f, "is a file")
    r = os.path.join(d, "r")
    os.makedirs(r)
    open(os.path.join(r, "labels"), "w").write("x")
    rc, _, err = sc("run", TINY, "-o", r, "-q")
    exit2("a directory that holds no run", rc, err, r, "holds no stylecost run")
    # A full disk while encoding a video (a 16 KB tmpfs; needs root, else skipped).
    full = os.path.join(d, "full")
    os.makedirs(full)
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=16k", "tmpfs", full],
                      capture_output=True).returncode == 0:
        try:
            t = os.path.join(d, "t.json")
            assert sc("plan", "carry", "--instance", "left_to_right", "-o", t, "-q")[0] == 0
            rc, _, err = sc("render", t, "-o", os.path.join(full, "v.mp4"))
            exit2("render on a full disk", rc, err, "v.mp4", "No space left on device")
            check(os.listdir(full) == [], "a partial video was left: %s" % os.listdir(full))
        finally:
            subprocess.run(["umount", full])
    else:
        print("full disk: skipped (no tmpfs mount without root)")
    shutil.rmtree(d)


# --- 6: devices as input files ---------------------------------------------------------------
def case_devices():
    for cmd in (["simulate", "/dev/zero", "-o", "/tmp/stylecost_dz.json"],
                ["render", "/dev/urandom", "-o", "/tmp/stylecost_dz.png"],
                ["run", "/dev/zero", "--check"],
                ["simulate", "/dev/stdin", "-o", "/tmp/stylecost_dz.json"]):
        rc, _, err = sc(*cmd, timeout=60, stdin=open("/dev/zero"))
        exit2(" ".join(cmd), rc, err, cmd[1],
              "expected a regular file")


# --- 6: hand-edited run and sweep files ------------------------------------------------------
def case_edited_files():
    d = tmp()
    base = os.path.join(d, "base")
    rc, _, err = sc("run", TINY, "-o", base, "-q")
    assert rc == 0, err

    def edit(name, rel, fn):
        dst = os.path.join(d, name)
        shutil.copytree(base, dst)
        p = os.path.join(dst, rel)
        with open(p) as f:
            j = json.load(f)
        j = fn(j)
        with open(p, "w") as f:
            json.dump(j, f)
        return dst

    def setf(k, v):
        def f(j):
            j[k] = v
            return j
        return f

    cases = [("fingerprint_number", "manifest.json", setf("fingerprint", 1), "fingerprint"),
             ("manifest_array", "manifest.json", lambda j: [], "manifest.json"),
             ("manifest_files", "manifest.json", setf("files", 7), None)]
    for name, rel, fn, needle in cases:
        dst = edit(name, rel, fn)
        rc, _, err = sc("run", TINY, "-o", dst, "-q")
        if needle:
            exit2(name, rc, err, needle)
        else:
            check(rc in (0, 2), "%s: rc %d %s" % (name, rc, err[-300:]))
    # An unreadable learning result is not finished: the job runs again from its label log.
    dst = edit("learning_array", "learning/sad_featurized.json", lambda j: [])
    rc, out, err = sc("run", TINY, "-o", dst, "-q")
    check(rc == 0 and "0 labels asked, 8 taken" in out,
          "learning result []: expected a resume from the label log, rc %d %s %s" % (rc, out, err))
    for field, value in (("batches", "x"), ("style", 7), ("cost", None)):
        dst = edit("learning_" + field, "learning/sad_featurized.json", setf(field, value))
        rc, out, err = sc("run", TINY, "-o", dst, "-q")
        check(rc == 0 and "0 labels asked, 8 taken" in out,
              "learning result %s=%r: expected a resume from the label log, rc %d %s" %
              (field, value, rc, err[-300:]))
    for field, value, needle in (("T", 7, "T: the cost was learned for T = 7"),
                                 ("training", 3, "training: expected an object")):
        dst = edit("cost_" + field, "costs/sad_featurized.cost.json", setf(field, value))
        rc, _, err = sc("run", TINY, "-o", dst, "-q")
        exit2("cost file %s=%r" % (field, value), rc, err, "sad_featurized.cost.json: " + needle)
    one = os.path.join(d, "one.yaml")
    open(one, "w").write("base: %s\ngrid:\n  seed: [1]\n" % TINY)
    sw = os.path.join(d, "sw")
    rc, _, err = sc("sweep", one, "-o", sw, "-q")
    assert rc == 0, err
    for field, value in (("index", "0"), ("run_dir", "../../elsewhere"), ("name", ".."),
                         ("file", "/etc/passwd")):
        with open(os.path.join(sw, "sweep.json")) as f:
            j = json.load(f)
        keep = j["points"][0][field]
        j["points"][0][field] = value
        open(os.path.join(sw, "sweep.json"), "w").write(json.dumps(j))
        rc, _, err = sc("run", "--sweep", sw, "--index", "0", "-q")
        exit2("sweep.json points[0].%s = %r" % (field, value), rc, err, "sweep.json",
              "points[0]." + field)
        rc, _, err = sc("sweep-report", sw)
        exit2("sweep-report, points[0].%s" % field, rc, err, "sweep.json", "points[0]." + field)
        j["points"][0][field] = keep
        open(os.path.join(sw, "sweep.json"), "w").write(json.dumps(j))
    shutil.rmtree(d)


# --- 8: label log repair ---------------------------------------------------------------------
def case_label_log():
    env = dict(os.environ, PYTHONPATH=ARGS.python_dir)
    p = subprocess.run(["/usr/bin/python3", os.path.join(DATA, "labellog_last_line.py")],
                       capture_output=True, text=True, env=env, timeout=300)
    out = p.stdout + p.stderr
    print(out.strip())
    check("typo: raised ValueError" in out and ":8: expected one JSON answer" in out,
          "a complete but invalid last line should be ValueError LOG:8")
    check("asked again 0" in out, "the query of the bad line was asked again")
    check("file lost its last answer: False" in out, "the bad last line was deleted")
    check("raised ValueError" in out.split("conflicting")[1] and "answered again" in out,
          "a conflicting second answer should be ValueError LOG:LINE: ... answered again")


# --- 2: one writer per directory, under kill -9 ----------------------------------------------
def start(*args):
    return subprocess.Popen([os.path.abspath(ARGS.stylecost)] + [str(a) for a in args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)


def finish(p, timeout=300):
    out, err = p.communicate(timeout=timeout)
    return p.returncode, out, err


def case_concurrency():
    rng = random.Random(int(os.environ.get("STYLECOST_TEST_SEED", "29")))
    t0 = time.time()
    d = tmp()
    # Trial 0: both complete or the second is refused; trial 1: the second with --fresh, the
    # first killed at a random moment.
    for trial in range(2):
        r = os.path.join(d, "run%d" % trial)
        a = start("run", TINY, "-o", r, "-q")
        time.sleep(rng.uniform(0.05, 2.0))
        b = start("run", TINY, "-o", r, "-q", *(["--fresh"] if trial % 2 else []))
        kill_a = trial == 1
        if kill_a:
            time.sleep(rng.uniform(0.0, 1.5))
            os.killpg(a.pid, signal.SIGKILL)
        ra, _, ea = finish(a)
        rb, _, eb = finish(b)
        if rb == 2:
            check("in use by process %d" % a.pid in eb,
                  "trial %d: the refused run should name process %d: %s" % (trial, a.pid, eb[-300:]))
        else:
            # b started after a had finished (or a was killed first): a resume or a fresh run.
            check(rb == 0, "trial %d: second run rc %d %s" % (trial, rb, eb[-300:]))
        check(kill_a or ra == 0, "trial %d: first run rc %d %s" % (trial, ra, ea[-300:]))
        # Whatever happened, a resume completes with every label exactly once.
        rc, out, err = sc("run", TINY, "-o", r, "-q")
        check(rc == 0, "trial %d: resume rc %d %s" % (trial, rc, err[-300:]))
        lines = labels_of(r)
        ids = [json.loads(l)["query"] for l in lines]
        check(len(ids) == 8 and len(set(ids)) == 8,
              "trial %d: %d label lines, %d distinct queries (expected 8 and 8)" %
              (trial, len(ids), len(set(ids))))
        print("trial %d: first rc %s%s, second rc %d; after resume 8 labels: %s" %
              (trial, ra, " (killed)" if kill_a else "", rb, len(set(ids)) == 8))
    print("%.1f s: two runs on one directory, 2 trials" % (time.time() - t0))
    # A run and a sweep point on one directory.
    one = os.path.join(d, "one.yaml")
    open(one, "w").write("base: %s\ngrid:\n  seed: [1]\n" % TINY)
    sw = os.path.join(d, "sw")
    rc, _, err = sc("sweep", one, "-o", sw, "-q")
    assert rc == 0, err
    with open(os.path.join(sw, "sweep.json")) as f:
        point = json.load(f)["points"][0]
    point_file = os.path.join(sw, point["file"])
    run_dir = os.path.join(sw, point["run_dir"])
    a = start("run", "--sweep", sw, "--index", "0", "-q")
    time.sleep(1.0)
    rb, _, eb = sc("run", point_file, "-o", run_dir, "-q")
    ra, _, ea = finish(a)
    check(ra == 0, "sweep point rc %d %s" % (ra, ea[-300:]))
    check(rb == 2 and "in use by process %d" % a.pid in eb,
          "a run on the point's directory while the point runs: rc %d %s" % (rb, eb[-300:]))
    with open(os.path.join(sw, "status", "0000.json")) as f:
        check(json.load(f)["status"] == "complete", "the point's status after the refused run")
    b = start("run", point_file, "-o", run_dir, "-q", "--fresh")
    time.sleep(0.8)
    ra2, _, ea2 = sc("run", "--sweep", sw, "--index", "0", "-q")
    rb2, _, eb2 = finish(b)
    check(rb2 == 0, "the --fresh run of the point's directory: rc %d %s" % (rb2, eb2[-300:]))
    check(ra2 == 2 and "in use by process %d" % b.pid in ea2,
          "the sweep point while a run holds its directory: rc %d %s" % (ra2, ea2[-300:]))
    with open(os.path.join(sw, "status", "0000.json")) as f:
        st = json.load(f)["status"]
    check(st == "complete", "a refused point must not mark the point failed: status %s" % st)
    check(len(labels_of(run_dir)) == 8, "the point's labels: %d lines" % len(labels_of(run_dir)))
    # The point killed at a random moment of a --fresh start: the next point run resumes (no
    # stale lock), its status ends complete, every label once.
    shutil.rmtree(run_dir)
    a = start("run", "--sweep", sw, "--index", "0", "-q")
    time.sleep(rng.uniform(0.3, 3.0))
    os.killpg(a.pid, signal.SIGKILL)
    finish(a)
    rc, _, err = sc("run", "--sweep", sw, "--index", "0", "-q")
    check(rc == 0, "the point after its process was killed: rc %d %s" % (rc, err[-300:]))
    with open(os.path.join(sw, "status", "0000.json")) as f:
        check(json.load(f)["status"] == "complete", "status after the killed point's resume")
    ids = [json.loads(l)["query"] for l in labels_of(run_dir)]
    check(len(ids) == 8 and len(set(ids)) == 8, "the point's labels after a kill: %s" % ids)
    print("%.1f s: a run and a sweep point" % (time.time() - t0))
    # A run and study --export on one directory (a complete run with videos).
    r = os.path.join(d, "study")
    rc, _, err = sc("run", TINY, "-o", r, "-q", "--video", "fast")
    assert rc == 0, err
    e = start("study", r, "--export")
    time.sleep(0.3)
    rb, _, eb = sc("run", TINY, "-o", r, "-q", "--video", "fast", "--fresh")
    re_, oe, ee = finish(e)
    check(re_ == 0, "study --export rc %d %s" % (re_, ee[-300:]))
    check(rb == 2 and "in use by process %d" % e.pid in eb and "study --export" in eb,
          "run --fresh during study --export: rc %d %s" % (rb, eb[-300:]))
    check(os.path.isfile(os.path.join(r, "human", "participants.csv")),
          "the export's files after the refused --fresh")
    # The export killed at a random moment: the next one takes the directory and completes.
    e = start("study", r, "--export")
    time.sleep(rng.uniform(0.1, 1.5))
    os.killpg(e.pid, signal.SIGKILL)
    finish(e)
    rc, _, err = sc("study", r, "--export")
    check(rc == 0, "study --export after a killed one: rc %d %s" % (rc, err[-300:]))
    check(os.path.isfile(os.path.join(r, "human", "participants.csv")), "the export's files")
    # An export while a --fresh run holds the directory (no videos: the run's ~3 s suffice).
    b = start("run", TINY, "-o", r, "-q", "--fresh")
    time.sleep(1.0)
    re2, _, ee2 = sc("study", r, "--export")
    rb2, _, eb2 = finish(b)
    check(rb2 == 0, "run --fresh rc %d %s" % (rb2, eb2[-300:]))
    check(re2 == 2 and "in use by process %d" % b.pid in ee2,
          "study --export during a run: rc %d %s" % (re2, ee2[-300:]))
    check(len(labels_of(r)) == 8, "the run's labels after --fresh: %d lines" % len(labels_of(r)))
    print("%.1f s: a run and study --export" % (time.time() - t0))
    shutil.rmtree(d)


# --- 11: messages name their place; fields are checked, not ignored -------------------------
def case_messages():
    d = tmp()
    t, n, f = (os.path.join(d, x) for x in ("t.json", "n.json", "f.json"))
    assert sc("plan", "carry", "--instance", "left_to_right", "-o", t)[0] == 0
    assert sc("train", "--style", "sad", "--cost", "nn", "--labels", "4", "-o", n)[0] == 0
    assert sc("train", "--style", "sad", "--labels", "4", "-o", f)[0] == 0

    def edited(src, name, fn, raw=None):
        with open(src) as fh:
            j = json.load(fh)
        fn(j)
        text = json.dumps(j) if raw is None else raw(json.dumps(j))
        out = os.path.join(d, name)
        open(out, "w").write(text)
        return out

    deep = edited(t, "deep.json", lambda j: j.update(result="@"),
                  lambda s: s.replace('"@"', "[" * 70 + "]" * 70))
    rc, _, err = sc("simulate", deep, "-o", os.path.join(d, "x.json"))
    exit2("JSON nested 70 deep", rc, err, "deep.json", "nested deeper than 64 levels at line 1")
    check("NaN" not in err, "the NaN hint is for syntax errors only: " + err)
    plan = ["plan", "carry", "--instance", "left_to_right", "-q", "--cost"]
    rc, _, err = sc(*plan, edited(n, "n2.json", lambda j: j.update(input_mean=j["input_mean"][:-1])))
    exit2("input_mean one short", rc, err, "n2.json: input_mean: expected 21 values")
    rc, _, err = sc(*plan, edited(f, "f2.json", lambda j: j["weights"].append(1.0)))
    exit2("a weight too many", rc, err, "f2.json: weights: expected 3 weights")
    rc, _, err = sc(*plan, edited(f, "f3.json", lambda j: j.update(weights=[1e308] * 3)))
    exit2("weights 1e308", rc, err, "f3.json: weights[0]: expected a finite weight")
    rc, _, err = sc("train", "--style", "sad", "--labels", "4", "--beta", "inf", "-o",
                    os.path.join(d, "b.json"))
    check(rc != 0 and "--beta: expected a finite number >= 0, got inf" in err,
          "--beta inf: rc %d %s" % (rc, err[:300]))
    rc, out, _ = sc("label", "--help")
    check("a new random one, also on loopback" in out, "label --help on the token: " + out[:200])
    rc, _, err = sc(*plan, edited(n, "n3.json", lambda j: j.update(activation="relu")))
    exit2("activation relu", rc, err, "n3.json: activation: expected \"tanh\"")
    rc, _, err = sc("simulate", edited(t, "t2.json", lambda j: j.update(times_s=j["times_s"][::-1])),
                    "-o", os.path.join(d, "x2.json"))
    exit2("times_s reversed", rc, err, "t2.json: times_s[0]: expected 0")
    dup = edited(t, "t3.json", lambda j: None,
                 lambda s: s.replace('"duration_s": 3.0', '"duration_s": 3.0, "duration_s": 700'))
    rc, _, err = sc("simulate", dup, "-o", os.path.join(d, "x3.json"))
    exit2("duplicate key", rc, err, "t3.json: not valid JSON: duplicate key 'duration_s' at line 1")
    shutil.rmtree(d)


# --- 9 and 10: the labeling server ------------------------------------------------------------
class LabelServer:
    """`stylecost label` of tests/web/tiny_human.yaml on a free loopback port."""

    def __init__(self, *extra):
        self.dir = tmp()
        human = os.path.join(os.path.dirname(HERE), "web", "tiny_human.yaml")
        self.p = subprocess.Popen([os.path.abspath(ARGS.stylecost), "label", human, "-o",
                                   os.path.join(self.dir, "run"), "--port", "0", "--bind",
                                   "127.0.0.1", "--fresh"] + list(extra),
                                  stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True,
                                  start_new_session=True)
        import re
        deadline = time.time() + 120
        self.port = self.token = None
        while time.time() < deadline:
            line = self.p.stderr.readline()
            if not line:
                raise AssertionError("the labeling server did not start")
            m = re.search(r"http://127\.0\.0\.1:(\d+)/label\?token=([0-9a-f]+)", line)
            if m:
                self.port, self.token = int(m.group(1)), m.group(2)
                break
        assert self.port, "no URL from the server"
        import threading
        threading.Thread(target=lambda: [None for _ in self.p.stderr], daemon=True).start()

    def req(self, method, path, body=None, timeout=20):
        import http.client
        c = http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)
        h = {"X-Stylecost-Token": self.token, "Content-Type": "application/json"}
        c.request(method, path, body=json.dumps(body) if body is not None else None, headers=h)
        r = c.getresponse()
        data = r.read()
        c.close()
        try:
            return r.status, json.loads(data or b"null")
        except ValueError:
            return r.status, data

    def next_query(self, who):
        for _ in range(240):
            st, j = self.req("GET", "/api/label/next?labeler=" + who)
            if st == 200 and (j or {}).get("query"):
                return j["query"]
            time.sleep(0.5)
        raise AssertionError("no query for " + who)

    def stop(self):
        os.killpg(self.p.pid, signal.SIGTERM)
        self.p.wait()
        shutil.rmtree(self.dir)


def case_lease():
    # The repro waits 62 s against the 60 s lease; here the lease is 2 s and the wait 3.5 s.
    s = LabelServer("--lease", "2")
    try:
        q = s.next_query("dave")
        time.sleep(3.5)
        st, j = s.req("POST", "/api/label/answer", {"labeler": "dave", "query": q["id"], "choice": "A"})
        check(st == 200, "an answer 3.5 s after a 2 s lease, nobody else asking: %s %s" % (st, j))
        # Another labeler's unexpired lease still wins.
        q2 = s.next_query("erin")
        st, j = s.req("POST", "/api/label/answer", {"labeler": "dave", "query": q2["id"], "choice": "B"})
        check(st == 409 and "not shown to dave" in j.get("error", ""),
              "dave answering erin's (unexpired) query: %s %s" % (st, j))
        st, j = s.req("POST", "/api/label/answer", {"labeler": "erin", "query": q2["id"], "choice": "B"})
        check(st == 200, "erin's own answer: %s %s" % (st, j))
    finally:
        s.stop()


def case_slowloris():
    import threading
    s = LabelServer()
    stop = [False]
    try:
        def drip():
            try:
                k = socket.create_connection(("127.0.0.1", s.port))
                k.sendall(b"GET /label HTTP/1.1\r\nHost: 127.0.0.1\r\n")
                while not stop[0]:
                    k.sendall(b"X")
                    time.sleep(1)
                k.close()
            except OSError:
                pass
        for n in (64, 200):
            stop[0] = False
            ts = [threading.Thread(target=drip, daemon=True) for _ in range(n)]
            for t in ts:
                t.start()
            time.sleep(1.5)
            lat, bad = [], 0
            t_end = time.time() + 6
            while time.time() < t_end:
                t0 = time.time()
                try:
                    st, _ = s.req("GET", "/api/label/next?labeler=zoe", timeout=2)
                    lat.append(time.time() - t0)
                    check(st == 200, "status %s" % st)
                except Exception:
                    bad += 1
                time.sleep(0.2)
            stop[0] = True
            for t in ts:
                t.join()
            lat.sort()
            print("%d slow clients: %d served, %d not within 2 s; median %.3f s, max %.3f s" %
                  (n, len(lat), bad, lat[len(lat) // 2] if lat else -1, lat[-1] if lat else -1))
            check(bad == 0 and lat, "%d slow clients: %d requests not served within 2 s" % (n, bad))
    finally:
        stop[0] = True
        s.stop()


CASES = {n[5:]: f for n, f in globals().items() if n.startswith("case_")}


def main():
    global ARGS
    ap = argparse.ArgumentParser()
    ap.add_argument("--stylecost", required=True)
    ap.add_argument("--python-dir", default="")
    ap.add_argument("case", choices=sorted(CASES))
    ARGS = ap.parse_args()
    global TINY
    quick = tmp()
    TINY = os.path.join(quick, "tiny.yaml")
    with open(os.path.join(DATA, "tiny.yaml")) as f, open(TINY, "w") as g:
        g.write(f.read() + "output:\n  plots: false\n  report: false\n")
    try:
        CASES[ARGS.case]()
    finally:
        shutil.rmtree(quick, ignore_errors=True)
    if FAILURES:
        print("%d failure(s)" % len(FAILURES))
        return 1
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
