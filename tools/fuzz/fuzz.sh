#!/usr/bin/env bash
# Fuzzes every input format with libFuzzer (tools/fuzz/README.md).
#   tools/fuzz/fuzz.sh [--runs N | --seconds S] [TARGET...]
# --runs N: N inputs per target (the benchmark: tools/fuzz/fuzz.sh --runs 125000 gives 1,000,000 over
# the 8 targets); --seconds S: S seconds per target (.ci/run: 8). Builds build-fuzz/ with clang
# (-fsanitize=fuzzer,address) first. The seed corpus is the shipped files, tests/fuzz/seeds/ and
# tests/data/repro/; what libFuzzer adds goes to build-fuzz/corpus/ (kept between runs). Writes
# build-fuzz/fuzz_summary.json and prints one line per target. Exit 1 if any target found a
# defect (its input is saved as build-fuzz/findings/TARGET/crash-*, with the log beside it).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${STYLECOST_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
MODE=runs
AMOUNT=2000
TARGETS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) MODE=runs; AMOUNT="${2:?--runs needs a number}"; shift 2 ;;
    --seconds) MODE=seconds; AMOUNT="${2:?--seconds needs a number}"; shift 2 ;;
    -h|--help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "tools/fuzz/fuzz.sh: unknown option $1 (expected --runs N or --seconds S)" >&2; exit 2 ;;
    *) TARGETS+=("$1"); shift ;;
  esac
done
case "$AMOUNT" in ''|*[!0-9]*) echo "tools/fuzz/fuzz.sh: --$MODE: expected a positive integer, got '$AMOUNT'" >&2; exit 2 ;; esac
ALL=(task experiment trajectory cost mjcf label_log http sweep study)
if [ ${#TARGETS[@]} -eq 0 ]; then TARGETS=("${ALL[@]}"); fi
for t in "${TARGETS[@]}"; do
  case " ${ALL[*]} " in *" $t "*) ;; *) echo "tools/fuzz/fuzz.sh: unknown target $t (expected: ${ALL[*]})" >&2; exit 2 ;; esac
done

# Debian's clang-14 and libFuzzer (tools/scripts/bootstrap.sh --tests installs them).
need=()
for p in clang-14 libfuzzer-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  SUDO=""; if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "tools/fuzz/fuzz.sh: installing ${need[*]}" >&2
  $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
    -DSTYLECOST_FUZZ=ON -DBUILD_TESTING=OFF >/dev/null
fi
echo "tools/fuzz/fuzz.sh: building the harnesses in $BUILD" >&2
cmake --build "$BUILD" -j"$(nproc)" --target fuzz_all -- --no-print-directory 2>&1 |
  { grep -v -E '^\[|^Consolidate|^Built target|Scanning|Building|Linking' || true; }
test "${PIPESTATUS[0]}" -eq 0

# Seeds: the shipped files of each format, and the committed seeds and reproducers.
seed_dir() {
  local t="$1" d="$BUILD/seeds/$1"
  rm -rf "$d"; mkdir -p "$d"
  case "$t" in
    task) cp "$ROOT"/tasks/data/*.yaml "$ROOT"/tests/data/*.yaml "$d"/ ;;
    experiment) cp "$ROOT"/experiments/*.yaml "$d"/ ;;
    sweep) cp "$ROOT"/experiments/sweeps/*.yaml "$d"/ ;;
    cost) cp "$ROOT"/tests/data/learned_costs/*.json "$d"/ ;;
    mjcf) find "$ROOT/assets" -name '*.xml' -exec cp --backup=numbered {} "$d"/ \; ;;
    *) ;;
  esac
  if [ -d "$ROOT/tests/fuzz/seeds/$t" ]; then cp "$ROOT/tests/fuzz/seeds/$t"/* "$d"/; fi
  case "$t" in
    task) cp "$ROOT"/tests/data/repro/*task*.yaml "$d"/ ;;
    experiment) cp "$ROOT"/tests/data/repro/*experiment*.yaml "$ROOT"/tests/data/repro2/*.yaml "$d"/ ;;
    sweep) cp "$ROOT"/tests/data/repro2/sweep_*.yaml "$d"/ ;;
    trajectory) cp "$ROOT"/tests/data/repro/*traj*.json "$d"/ ;;
    cost) cp "$ROOT"/tests/data/repro/*cost*.json "$d"/ ;;
  esac
}

status=0
summary="["
sep=""
for t in "${TARGETS[@]}"; do
  seed_dir "$t"
  corpus="$BUILD/corpus/$t"
  findings="$BUILD/findings/$t"
  mkdir -p "$corpus" "$findings"
  log="$findings/fuzz.log"
  if [ "$MODE" = runs ]; then limit=(-runs="$AMOUNT"); else limit=(-max_total_time="$AMOUNT"); fi
  start=$(python3 -c 'import time; print(time.time())')
  # STYLECOST_FUZZ_MESSAGES_DIR=DIR: every input error's message goes to DIR/TARGET.txt, for
  # tools/fuzz/audit_messages.py (does each name its place?).
  messages=()
  if [ -n "${STYLECOST_FUZZ_MESSAGES_DIR:-}" ]; then
    mkdir -p "$STYLECOST_FUZZ_MESSAGES_DIR"
    messages=(env "STYLECOST_FUZZ_MESSAGES=$STYLECOST_FUZZ_MESSAGES_DIR/$t.txt")
  fi
  set +e
  # -rss_limit_mb: MuJoCo allocates its arena per model; -timeout: a hang is 10 s on one input.
  ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 "${messages[@]}" "$BUILD/tools/fuzz/fuzz_$t" "${limit[@]}" \
    -timeout=10 -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$findings/" "$corpus" "$BUILD/seeds/$t" >"$log" 2>&1
  rc=$?
  set -e
  secs=$(python3 -c "import time; print('%.2f' % (time.time() - $start))")
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  runs=${runs:-0}
  defect=$(grep -m1 -E 'stylecost fuzz defect|ERROR: AddressSanitizer|ERROR: libFuzzer|SUMMARY:' "$log" || true)
  if [ $rc -ne 0 ]; then status=1; fi
  printf '%-11s %9d inputs in %6.1f s (%6.0f/s)  %s\n' "$t" "$runs" "$secs" \
    "$(python3 -c "print($runs / max($secs, 1e-9))")" "$([ $rc -eq 0 ] && echo ok || echo "DEFECT: $defect (log: $log)")"
  summary+="$sep{\"target\": \"$t\", \"inputs\": $runs, \"seconds\": $secs, \"exit\": $rc}"
  sep=", "
done
summary+="]"
echo "$summary" | python3 -c 'import json,sys; d=json.load(sys.stdin); json.dump({"targets": d, "inputs": sum(t["inputs"] for t in d), "defects": sum(t["exit"] != 0 for t in d)}, open(sys.argv[1] + ".tmp", "w"), indent=1)' "$BUILD/fuzz_summary.json"
mv "$BUILD/fuzz_summary.json.tmp" "$BUILD/fuzz_summary.json"
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print("all targets: %d inputs, %d with a defect" % (d["inputs"], d["defects"]))' "$BUILD/fuzz_summary.json"
exit $status
