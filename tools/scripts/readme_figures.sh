#!/usr/bin/env bash
# Remakes the README's pictures (assets/readme/) with the project's own commands: the paper
# experiment (learning curves, Study 1 ratings), a stimulus frame of its learned happy motion,
# the paper_seeds sweep's learning curves and the Python example's hand-height plot.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
"$ROOT/tools/scripts/bootstrap.sh"
BIN="${STYLECOST_BUILD_DIR:-$ROOT/build}/tools/stylecost"
RUN="$ROOT/out/runs/paper"
"$BIN" run "$ROOT/experiments/paper.yaml" -o "$RUN" --fresh --quiet
mkdir -p "$ROOT/assets/readme"
cp "$RUN/plots/learning_curves.png" "$RUN/plots/study1_ratings.png" "$ROOT/assets/readme/"
T="$RUN/trajectories/carry/held_out_left_to_right"
"$BIN" render "$T/happy_featurized.json" --side-by-side "$T/sad_featurized.json" \
  -o "$ROOT/assets/readme/happy_vs_sad.png" --preset study --quiet
SW="$ROOT/out/sweeps/paper_seeds"
rm -rf "$SW"
"$BIN" sweep "$ROOT/experiments/sweeps/paper_seeds.yaml" -o "$SW" --local -q
cp "$SW/plots/sweep_learning.png" "$ROOT/assets/readme/"
PY="$ROOT/out/python_example"
PYTHONPATH="${STYLECOST_BUILD_DIR:-$ROOT/build}/python" /usr/bin/python3 \
  "$ROOT/tools/python/examples/plan_with_learned_cost.py" "$PY"
cp "$PY/hand_height.png" "$ROOT/assets/readme/python_hand_height.png"
ls -l "$ROOT/assets/readme"
