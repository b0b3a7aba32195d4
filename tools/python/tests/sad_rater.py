#!/usr/bin/env python3
"""The learn/README.md example external rater: prefers the motion whose hand is lower on
average ("sad"). Its rule is the same as test_stylecost.py's Python rater."""
import json
import sys

for line in sys.stdin:
    q = json.loads(line)

    def mean_z(m):
        return sum(p[2] for p in m["ee_position_m"]) / len(m["ee_position_m"])

    za, zb = mean_z(q["a"]), mean_z(q["b"])
    choice = "tie" if abs(za - zb) < 1e-3 else ("A" if za < zb else "B")
    print(json.dumps({"id": q["id"], "choice": choice}), flush=True)
