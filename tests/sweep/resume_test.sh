#!/usr/bin/env bash
# A sweep that lost a point mid-run (SIGKILL of its whole process group) is finished by running
# it again: the complete point is not recomputed (its files untouched), the killed one resumes
# from its label log, and both equal an uninterrupted sweep byte for byte.
# Usage: resume_test.sh STYLECOST_BINARY TEST_DATA_SWEEP_DIR
set -euo pipefail
BIN="$1"
SW="$2/resume_sweep.yaml"
W="$(mktemp -d /tmp/stylecost_resume_test.XXXXXX)"
trap 'rm -rf "$W"' EXIT
"$BIN" sweep "$SW" -o "$W/ref" --local -j 2 -q >/dev/null
"$BIN" sweep "$SW" -o "$W/k" >/dev/null
"$BIN" run --sweep "$W/k" --index 0 -q >/dev/null
p0="$W/k/runs/tiny-0000"
before="$(stat -c %Y.%N "$p0/metrics.json" "$p0/manifest.json" | md5sum)"
setsid "$BIN" run --sweep "$W/k" --index 1 --jobs 1 -q >"$W/killed.log" 2>&1 &
pid=$!
log="$W/k/runs/tiny-0001/labels/happy_featurized.jsonl"
for _ in $(seq 600); do
  if [ -f "$log" ] && [ "$(wc -l <"$log")" -ge 8 ]; then break; fi
  sleep 0.02
done
if grep -q '"status": "complete"' "$W/k/runs/tiny-0001/manifest.json" 2>/dev/null; then
  echo "FAIL: point 1 finished before it could be killed"; exit 1
fi
kill -9 -- "-$pid"
wait "$pid" 2>/dev/null || true
echo "killed point 1 with $(wc -l <"$log") label log lines"
out="$("$BIN" sweep "$SW" -o "$W/k" --local -j 2 2>&1)"
echo "$out"
fail=0
echo "$out" | grep -q "1 complete before, 1 to run" || { echo "FAIL: expected 1 point to run"; fail=1; }
after="$(stat -c %Y.%N "$p0/metrics.json" "$p0/manifest.json" | md5sum)"
[ "$before" = "$after" ] || { echo "FAIL: the complete point's files were rewritten"; fail=1; }
[ ! -f "$W/k/logs/0000.log" ] || { echo "FAIL: the complete point was started again"; fail=1; }
grep -E "[1-9][0-9]* taken from earlier label logs" "$W/k/logs/0001.log" ||
  { echo "FAIL: point 1 did not resume from its label log"; cat "$W/k/logs/0001.log"; fail=1; }
for p in tiny-0000 tiny-0001; do
  cmp "$W/ref/runs/$p/metrics.json" "$W/k/runs/$p/metrics.json" ||
    { echo "FAIL: $p differs from the uninterrupted sweep"; fail=1; }
done
[ "$fail" = 0 ] && echo "PASS: the resumed sweep equals the uninterrupted one"
exit "$fail"
