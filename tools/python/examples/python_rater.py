#!/usr/bin/env python3
"""A Python rater used for training: it calls a motion "more happy" when the hand is higher on
average and moves faster at its peak (any Python code can answer: a model, a GUI, a dataset).
The answers go to the label log as they arrive; the learned cost file is written at the end.

  PYTHONPATH=build/python /usr/bin/python3 tools/python/examples/python_rater.py [OUT_DIR]
"""
import os
import sys

import numpy as np

import stylecost as sc

out = sys.argv[1] if len(sys.argv) > 1 else "out/python_example"
os.makedirs(out, exist_ok=True)


def happiness(m):
    speed = np.linalg.norm(m["ee_velocity"], axis=1)
    return m["ee_position"][:, 2].mean() + 0.05 * speed.max()


def rater(query):
    a, b = happiness(query["a"]), happiness(query["b"])
    return "tie" if abs(a - b) < 1e-4 else ("A" if a > b else "B")


log = os.path.join(out, "python_rater.labels.jsonl")
if os.path.exists(log):
    os.remove(log)
r = sc.train("happy", rater=rater, labels=16, tasks=["carry", "handover"], label_log=log,
             out=os.path.join(out, "happy_python.json"),
             progress=lambda b: print("  batch %d: %d labels" % (b["batch"], b["labels"])))
c = r["cost"]
print("w_happy:", ", ".join("%s %.3f" % (l, w) for l, w in zip(c.weight_labels, c.weights)))
