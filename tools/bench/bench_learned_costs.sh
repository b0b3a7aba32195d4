#!/usr/bin/env bash
# Issue 27's learned-cost targets: planning with the costs experiments/paper.yaml learns, over
# seeds, against SSD on the same generated instances (bench-plan -n N --T 10 per cost file).
# Prints, per cost kind and task, the median and p90 solve times as multiples of SSD's medians
# and p90s, and the success over every plan; writes every bench-plan JSON under OUT.
# Usage: tools/bench/bench_learned_costs.sh [SEEDS=5] [N=30] [ROBOT=jaco7] [OUT=a new temp dir]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BIN="${STYLECOST_BUILD_DIR:-$ROOT/build}/tools/stylecost"
SEEDS="${1:-5}"; N="${2:-30}"; ROBOT="${3:-jaco7}"; OUT="${4:-$(mktemp -d)}"
mkdir -p "$OUT"
"$BIN" bench-plan -n "$N" --T 10 --robot "$ROBOT" --json "$OUT/ssd.json" >/dev/null 2>&1
for s in $(seq "$SEEDS"); do
  sed "s/^seed: 1$/seed: $s/" "$ROOT/experiments/paper.yaml" > "$OUT/paper_$s.yaml"
  "$BIN" run "$OUT/paper_$s.yaml" -q --fresh --robot "$ROBOT" -o "$OUT/run$s" >/dev/null
  for f in "$OUT/run$s"/costs/*.cost.json; do
    name="$(basename "$f" .cost.json)"
    "$BIN" bench-plan -n "$N" --T 10 --robot "$ROBOT" --cost "$f" \
      --json "$OUT/seed${s}_$name.json" >/dev/null 2>&1
  done
  echo "seed $s: done" >&2
done
/usr/bin/python3 - "$OUT" <<'PY'
import glob, json, os, statistics, sys
out = sys.argv[1]
q = lambda v, p: sorted(v)[min(len(v) - 1, int(p * len(v)))]
ssd = {r["task"]: r for r in json.load(open(out + "/ssd.json"))["results"]}
rows, ok, total = {}, 0, 0
for f in sorted(glob.glob(out + "/seed*_*.json")):
    kind = os.path.basename(f).split("_", 1)[1][:-5]  # happy_neural, ...
    for r in json.load(open(f))["results"]:
        rows.setdefault((kind, r["task"]), []).extend(r["times_ms"])
        ok += sum(p["status"] == "success" for p in r["plans"])
        total += len(r["plans"])
# x_med: median / SSD's median; x_p90: p90 / SSD's median (issue 27: <= 1.5 and <= 3);
# x_p90p: p90 / SSD's p90.
print("%-22s %-9s %6s %8s %8s %6s %6s %6s" % ("cost", "task", "plans", "median", "p90", "x_med",
                                            "x_p90", "x_p90p"))
for (kind, task), t in sorted(rows.items()):
    s = ssd[task]
    print("%-22s %-9s %6d %8.2f %8.2f %6.2f %6.2f %6.2f" % (
        kind, task, len(t), statistics.median(t), q(t, 0.9), statistics.median(t) / s["median_ms"],
        q(t, 0.9) / s["median_ms"], q(t, 0.9) / s["p90_ms"]))
for task, s in ssd.items():
    print("%-22s %-9s %6d %8.2f %8.2f" % ("ssd", task, s["n"], s["median_ms"], s["p90_ms"]))
print("success: %d of %d plans (%.2f%%); JSONs in %s" % (ok, total, 100.0 * ok / total, out))
PY
