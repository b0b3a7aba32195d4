#!/usr/bin/env bash
# Behaviour unchanged? Builds another commit (default: main's last commit before the working
# tree, HEAD) in a cached worktree under build/behaviour/, runs experiments/quickstart.yaml and
# experiments/paper.yaml with both builds and compares every data file byte for byte
# (metrics.json, the CSVs, plot_data.json; manifest.json holds timings and is left out), and
# stats.json's tests to 1e-12. Exit 0 when all match, 1 otherwise.
#   tools/scripts/check_behaviour.sh [REF] [EXPERIMENT.yaml ...]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
REF="${1:-HEAD}"
shift || true
EXPERIMENTS=("$@")
[ ${#EXPERIMENTS[@]} -gt 0 ] || EXPERIMENTS=("$ROOT/experiments/quickstart.yaml" "$ROOT/experiments/paper.yaml")
BUILD="${STYLECOST_BUILD_DIR:-$ROOT/build}"
SHA="$(git -C "$ROOT" rev-parse "$REF")"
WT="$BUILD/behaviour/$SHA"
if [ ! -x "$WT/build/tools/stylecost" ]; then
  echo "building $REF ($SHA) in $WT" >&2
  rm -rf "$WT"
  git -C "$ROOT" worktree prune
  git -C "$ROOT" worktree add --detach "$WT" "$SHA" >/dev/null
  cmake -S "$WT" -B "$WT/build" -DBUILD_TESTING=OFF >/dev/null
  cmake --build "$WT/build" -j"$(nproc)" --target stylecost >/dev/null
fi
[ -n "${STYLECOST_NO_BOOTSTRAP:-}" ] || "$ROOT/tools/scripts/bootstrap.sh" >/dev/null
OUT="$(mktemp -d)"
trap 'rm -rf "$OUT"' EXIT
status=0
for e in "${EXPERIMENTS[@]}"; do
  n="$(basename "$e" .yaml)"
  for side in ref new; do
    bin="$BUILD/tools/stylecost"
    [ "$side" = ref ] && bin="$WT/build/tools/stylecost"
    "$bin" run "$e" -o "$OUT/$side/$n" --fresh --quiet >"$OUT/$side-$n.log" 2>&1 || {
      echo "$n: the $side build failed:"; tail -5 "$OUT/$side-$n.log"; status=1; }
  done
  for f in metrics.json learning_curve.csv motions.csv study1_ratings.csv study1_choices.csv \
           study2_ranks.csv weights.csv plot_data.json; do
    [ -e "$OUT/ref/$n/$f" ] || [ -e "$OUT/new/$n/$f" ] || continue
    if cmp -s "$OUT/ref/$n/$f" "$OUT/new/$n/$f"; then
      echo "$n/$f: identical"
    else
      echo "$n/$f: DIFFERS"; status=1
    fi
  done
  /usr/bin/python3 - "$OUT/ref/$n/stats.json" "$OUT/new/$n/stats.json" "$n" <<'PY' || status=1
import json, sys
a, b = (json.load(open(p))["tests"] for p in sys.argv[1:3])
bad = len(a) != len(b)
for x, y in zip(a, b):
    for k, v in x.items():
        w = y.get(k)
        if isinstance(v, float) and isinstance(w, float):
            bad |= abs(v - w) > 1e-12
        else:
            bad |= v != w
print("%s/stats.json: %s (%d tests)" % (sys.argv[3], "DIFFERS" if bad else "same to 1e-12", len(b)))
sys.exit(1 if bad else 0)
PY
done
exit $status
