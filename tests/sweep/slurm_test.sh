#!/usr/bin/env bash
# A sweep under a real one-node Slurm (slurm-wlm and munge from Debian, installed by
# tools/scripts/test.sh): starts munged, slurmctld and slurmd through tools/scripts/slurm_local.sh (a
# configuration of its own: ports, sockets and spool folders; nothing in /etc changed), runs the
# same sweep locally and with `--slurm --submit`, and checks that every point ran as an array task with byte-identical
# metrics.json, and that the aggregation job ran after the array. The daemons are stopped by
# their pids on every exit. Needs root (the daemons); otherwise exit 77 (CTest: skipped).
# Usage: slurm_test.sh STYLECOST_BINARY TEST_DATA_SWEEP_DIR
set -euo pipefail
BIN="$1"
DATA="$2"
if [ "$(id -u)" -ne 0 ]; then
  echo "SKIPPED: starting munged, slurmctld and slurmd needs root (this is uid $(id -u))"
  exit 77
fi
SLURM_LOCAL="$(dirname "$0")/../../tools/scripts/slurm_local.sh"
W="$(mktemp -d /tmp/stylecost_slurm_test.XXXXXX)"
stop() {
  bash "$SLURM_LOCAL" stop "$W/slurm_daemons"
  if [ "${KEEP:-0}" = 1 ]; then echo "kept $W"; else rm -rf "$W"; fi
}
trap stop EXIT
conf="$(bash "$SLURM_LOCAL" start "$W/slurm_daemons")"  # exits here when it fails
eval "$conf"

SWEEP="$DATA/tiny_sweep.yaml"
t0=$(date +%s.%N)
"$BIN" sweep "$SWEEP" -o "$W/local" --local -j 2 -q
t1=$(date +%s.%N)
out="$("$BIN" sweep "$SWEEP" -o "$W/slurm" --slurm --submit --cpus-per-task 1 --partition stylecost)"
echo "$out"
jid=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["array_job"])' "$W/slurm/slurm_jobs.json")
rid=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["aggregate_job"])' "$W/slurm/slurm_jobs.json")
for _ in $(seq 1200); do
  [ -z "$(squeue -h -j "$jid,$rid" 2>/dev/null)" ] && break
  sleep 0.25
done
[ -z "$(squeue -h -j "$jid,$rid" 2>/dev/null)" ] || { echo "FAIL: jobs still queued after 300 s"; squeue; exit 1; }
t2=$(date +%s.%N)
echo "local: $(echo "$t1 - $t0" | bc) s; slurm (submit to last job's end): $(echo "$t2 - $t1" | bc) s"

fail=0
n=$(/usr/bin/python3 -c 'import json,sys; print(len(json.load(open(sys.argv[1]))["points"]))' "$W/slurm/sweep.json")
for i in $(seq 0 $((n - 1))); do
  name=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["points"][int(sys.argv[2])]["name"])' "$W/slurm/sweep.json" "$i")
  log="$W/slurm/logs/slurm-${jid}_${i}.out"
  if ! grep -q "slurm job $jid task $i on" "$log" 2>/dev/null; then
    echo "FAIL: point $i: no array task line in $log"; fail=1
  fi
  if ! /usr/bin/python3 - "$W/slurm/status/$(printf %04d "$i").json" "$jid" "$i" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
ok = s["status"] == "complete" and s.get("slurm_array_job_id") == sys.argv[2] \
    and s.get("slurm_array_task_id") == sys.argv[3]
print("point %s: %s, slurm job %s task %s" % (sys.argv[3], s["status"],
      s.get("slurm_array_job_id"), s.get("slurm_array_task_id")))
sys.exit(0 if ok else 1)
PY
  then fail=1; fi
  if ! cmp "$W/local/runs/$name/metrics.json" "$W/slurm/runs/$name/metrics.json"; then
    echo "FAIL: point $i ($name): metrics.json differs between the local and the Slurm run"; fail=1
  fi
done
# The aggregation job ran after the array and wrote the table and the page.
grep -q "$n of $n points complete" "$W/slurm/logs/slurm-report-$rid.out" ||
  { echo "FAIL: the aggregation job's log:"; cat "$W/slurm/logs/slurm-report-$rid.out"; fail=1; }
[ -f "$W/slurm/sweep_metrics.csv" ] && [ -f "$W/slurm/sweep.html" ] ||
  { echo "FAIL: no sweep_metrics.csv or sweep.html from the aggregation job"; fail=1; }
# Submitting a finished sweep again submits nothing.
again="$("$BIN" sweep "$SWEEP" -o "$W/slurm" --slurm --submit)"
echo "$again" | grep -q "nothing to submit" || { echo "FAIL: resubmission: $again"; fail=1; }
[ "$fail" = 0 ] && echo "PASS: $n points under Slurm job $jid, identical to the local run"
exit "$fail"
