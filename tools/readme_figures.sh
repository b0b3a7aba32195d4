#!/usr/bin/env bash
# Remakes the README's pictures (assets/readme/) with the project's own commands: the paper
# experiment (learning curves, Study 1 ratings) and a stimulus frame of its learned happy motion.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/tools/bootstrap.sh"
BIN="${STYLECOST_BUILD_DIR:-$ROOT/build}/tools/stylecost"
RUN="$ROOT/out/runs/paper"
"$BIN" run "$ROOT/experiments/paper.yaml" -o "$RUN" --fresh --quiet
mkdir -p "$ROOT/assets/readme"
cp "$RUN/plots/learning_curves.png" "$RUN/plots/study1_ratings.png" "$ROOT/assets/readme/"
T="$RUN/trajectories/carry/held_out_left_to_right"
"$BIN" render "$T/happy_featurized.json" --side-by-side "$T/sad_featurized.json" \
  -o "$ROOT/assets/readme/happy_vs_sad.png" --preset study --quiet
ls -l "$ROOT/assets/readme"
