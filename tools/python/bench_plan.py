#!/usr/bin/env python3
"""The overhead of a Python plan() call over the C++ call it wraps, at T = 10: for every
instance of the three shipped tasks, N calls; per call the Python wall time (time.perf_counter
around sc.plan) against the planner's own wall time (result["wall_time_s"], measured inside
Planner::Plan). Then the GIL: the same plans by two threads at once against one thread doing
both shares (wall-time ratio, median of --reps; ~0.5 on two idle cores). Prints the medians and
writes JSON.

  PYTHONPATH=build/python /usr/bin/python3 tools/python/bench_plan.py [-n 20] [-o FILE]
"""
import argparse
import json
import statistics
import threading
import time

import stylecost as sc

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("-n", type=int, default=20, help="calls per instance")
ap.add_argument("--reps", type=int, default=7, help="serial/parallel repetitions")
ap.add_argument("-o", "--out", default="")
a = ap.parse_args()
rows = []
for name in ("carry", "place", "handover"):
    task = sc.load_task(name)
    for inst in task.instances:
        sc.plan(task, inst.name)  # warm: the task's planner is made once
        for _ in range(a.n):
            t0 = time.perf_counter()
            _, r = sc.plan(task, inst.name, T=10)
            py = time.perf_counter() - t0
            rows.append({"task": name, "instance": inst.name, "python_s": py,
                         "cpp_s": r["wall_time_s"], "ok": r["ok"]})
py = statistics.median(r["python_s"] for r in rows)
cpp = statistics.median(r["cpp_s"] for r in rows)
over = statistics.median(r["python_s"] - r["cpp_s"] for r in rows)
rel = statistics.median((r["python_s"] - r["cpp_s"]) / r["cpp_s"] for r in rows)
out = {"calls": len(rows), "median_python_ms": 1e3 * py, "median_cpp_ms": 1e3 * cpp,
       "median_overhead_us": 1e6 * over, "median_overhead_fraction": rel,
       "failed": sum(not r["ok"] for r in rows)}
print("%d plan calls at T = 10: median %.2f ms from Python, %.2f ms inside the C++ planner; "
      "overhead median %.0f us (%.2f%%)" % (len(rows), 1e3 * py, 1e3 * cpp, 1e6 * over,
                                            100 * rel))
carry = sc.load_task("carry")
names = [i.name for i in carry.instances] * 4


def work():
    for n in names:
        sc.plan(carry, n)


work()
ratios = []
for _ in range(a.reps):
    t0 = time.perf_counter()
    work()
    work()
    serial = time.perf_counter() - t0
    threads = [threading.Thread(target=work) for _ in range(2)]
    t0 = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    ratios.append((time.perf_counter() - t0) / serial)
out["two_thread_ratio_median"] = statistics.median(ratios)
out["two_thread_ratios"] = ratios
print("two threads: %.2f of one thread's wall time (median of %d; range %.2f-%.2f)" %
      (statistics.median(ratios), len(ratios), min(ratios), max(ratios)))
if a.out:
    json.dump({"summary": out, "calls": rows}, open(a.out, "w"), indent=1)
