#!/usr/bin/env bash
# The overhead of a local sweep: the wall time of `stylecost sweep SWEEP --local -j 1` (points
# as processes, status files, the aggregation: table, plots, page) against running the same
# point files one after another with `stylecost run`. Repeats both R times and prints the
# medians; writes DIR/bench_sweep.json.
# Usage: tools/bench/bench_sweep.sh [SWEEP (experiments/sweeps/paper_seeds.yaml)] [R (3)] [DIR]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BIN="${STYLECOST_BUILD_DIR:-$ROOT/build}/tools/stylecost"
SWEEP="${1:-$ROOT/experiments/sweeps/paper_seeds.yaml}"
R="${2:-3}"
DIR="${3:-$ROOT/out/bench_sweep}"
rm -rf "$DIR" && mkdir -p "$DIR"
now() { date +%s.%N; }
seq_t=()
sweep_t=()
run_seq() {
  local r="$1" t0 rc
  "$BIN" sweep "$SWEEP" -o "$DIR/seq$r" >/dev/null
  t0=$(now)
  for f in "$DIR/seq$r"/points/*.yaml; do
    rc=0
    "$BIN" run "$f" -o "$DIR/seq$r/runs/$(basename "$f" .yaml)" -q >/dev/null || rc=$?
    [ "$rc" -le 1 ] || { echo "$f: exit $rc" >&2; exit 1; }  # 1: some plans failed, complete
  done
  seq_t+=("$(echo "$(now) - $t0" | bc)")
}
run_sweep() {
  local r="$1" t0
  t0=$(now)
  "$BIN" sweep "$SWEEP" -o "$DIR/sweep$r" --local -j 1 -q >/dev/null || { echo "sweep failed" >&2; exit 1; }
  sweep_t+=("$(echo "$(now) - $t0" | bc)")
}
for r in $(seq "$R"); do
  # Alternate the order: this VM's speed drifts by 10-20% over minutes.
  if [ $((r % 2)) = 1 ]; then run_seq "$r"; run_sweep "$r"; else run_sweep "$r"; run_seq "$r"; fi
  echo "repeat $r: one after another ${seq_t[-1]} s, sweep --local -j 1 ${sweep_t[-1]} s" >&2
done
/usr/bin/python3 - "$DIR" "$SWEEP" "${#seq_t[@]}" "${seq_t[@]}" "${sweep_t[@]}" <<'PY'
import json, statistics, sys
d, sweep, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
seq = [float(x) for x in sys.argv[4:4 + n]]
sw = [float(x) for x in sys.argv[4 + n:4 + 2 * n]]
ms, mw = statistics.median(seq), statistics.median(sw)
out = {"sweep": sweep, "repeats": n, "one_after_another_s": seq, "sweep_local_j1_s": sw,
       "median_one_after_another_s": ms, "median_sweep_s": mw, "overhead": mw / ms - 1}
json.dump(out, open(d + "/bench_sweep.json", "w"), indent=1)
print("median over %d: one after another %.1f s, sweep --local -j 1 %.1f s, overhead %+.1f%%"
      % (n, ms, mw, 100 * (mw / ms - 1)))
PY
