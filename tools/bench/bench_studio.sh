#!/usr/bin/env bash
# The studio's figure of merit: slider release -> the new motion on screen, in headless Chromium
# (tests/web/studio_test.py --run), with the learned costs of experiments/paper.yaml over seeds
# and the three tasks. Prints each run's median and p90 and the pooled median and p90 (ms).
# Usage: tools/bench/bench_studio.sh [SEEDS=3] [RELEASES=24] [ROBOT=jaco7]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BIN="${STYLECOST_BUILD_DIR:-$ROOT/build}/tools/stylecost"
SEEDS="${1:-3}"; RELEASES="${2:-24}"; ROBOT="${3:-jaco7}"
SCRATCH="$(mktemp -d)"
trap 'rm -rf "$SCRATCH"' EXIT
declare -A INSTANCE=([carry]=held_out_left_to_right [place]=held_out_table_to_shelf
  [handover]=held_out_table_to_person)
for s in $(seq "$SEEDS"); do
  sed "s/^seed: 1$/seed: $s/" "$ROOT/experiments/paper.yaml" > "$SCRATCH/paper_$s.yaml"
  "$BIN" run "$SCRATCH/paper_$s.yaml" -q --fresh --robot "$ROBOT" -o "$SCRATCH/run$s" >/dev/null
  for t in carry place handover; do
    /usr/bin/python3 "$ROOT/tests/web/studio_test.py" --stylecost "$BIN" --work "$SCRATCH" \
      --run "$SCRATCH/run$s" --task "$t" --instance "${INSTANCE[$t]}" --robot "$ROBOT" \
      --moves "$RELEASES" --report "$SCRATCH/studio_${s}_$t.json" >/dev/null
    echo "seed $s $t: done" >&2
  done
done
/usr/bin/python3 - "$SCRATCH" <<'PY'
import glob, json, statistics, sys
lat, plan = [], []
for f in sorted(glob.glob(sys.argv[1] + "/studio_*.json")):
    r = json.load(open(f))
    lat += r["latency_ms"]
    plan += [p["server"]["plan"] for p in r["parts"]]
    print("%s: median %.0f ms, p90 %.0f ms over %d releases" % (
        f.rsplit("/", 1)[1], r["median_ms"], r["p90_ms"], r["releases"]))
q = lambda v, p: sorted(v)[min(len(v) - 1, int(p * len(v)))]
print("pooled over %d releases: latency median %.0f ms, p90 %.0f ms; plan median %.0f ms, "
      "p90 %.0f ms" % (len(lat), statistics.median(lat), q(lat, 0.9), statistics.median(plan),
                       q(plan, 0.9)))
PY
