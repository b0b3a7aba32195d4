#!/usr/bin/env bash
# Quick start, command 2: install, build, then run the whole test suite through CTest.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
"$ROOT/tools/scripts/bootstrap.sh" --tests
cd "${STYLECOST_BUILD_DIR:-$ROOT/build}"
exec ctest --output-on-failure -j"$(nproc)" "$@"
