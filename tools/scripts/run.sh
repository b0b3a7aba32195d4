#!/usr/bin/env bash
# Quick start, command 1: install, build, then run the main job on the built-in default: the
# experiment experiments/quickstart.yaml (learning, held-out planning and execution, simulated
# studies, plots, report in out/runs/quickstart/). Extra arguments go to `stylecost run`, e.g.
# another experiment file is `tools/scripts/run.sh --fresh` ... or `stylecost run FILE` directly.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
"$ROOT/tools/scripts/bootstrap.sh"
cd "$ROOT"
exec "${STYLECOST_BUILD_DIR:-$ROOT/build}/tools/stylecost" run "$ROOT/experiments/quickstart.yaml" \
  -o "$ROOT/out/runs/quickstart" --fresh "$@"
