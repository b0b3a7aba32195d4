#!/usr/bin/env bash
# Benchmark of `stylecost run`: runs an experiment N times (fresh, into a scratch directory)
# and prints the median wall time of the whole run and of each phase (from manifest.json).
# Usage: tools/bench/bench_experiment.sh EXPERIMENT.yaml [N=3] [extra stylecost run flags, e.g. --video fast]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BIN="${STYLECOST_BUILD_DIR:-$ROOT/build}/tools/stylecost"
FILE="$1"; N="${2:-3}"; shift; shift || true
SCRATCH="$(mktemp -d)"
trap 'rm -rf "$SCRATCH"' EXIT
for i in $(seq "$N"); do
  s=$(date +%s.%N)
  "$BIN" run "$FILE" -q --fresh -o "$SCRATCH/run$i" "$@" >/dev/null
  e=$(date +%s.%N)
  awk -v s="$s" -v e="$e" -v i="$i" 'BEGIN { printf "run %d: %.2f s (wall, process)\n", i, e - s }' >&2
done
/usr/bin/python3 - "$SCRATCH" "$N" <<'PY'
import json, statistics, sys
d, n = sys.argv[1], int(sys.argv[2])
ms = [json.load(open("%s/run%d/manifest.json" % (d, i)))["timing"] for i in range(1, n + 1)]
keys = ["total_s", "heldout_pool_s", "learning_s", "evaluation_s", "render_s", "report_s"]
print("median over %d runs (s): " % n + ", ".join(
    "%s %.2f" % (k[:-2], statistics.median(m.get(k, 0) for m in ms)) for k in keys))
PY
