#!/usr/bin/env bash
# Quick start, command 1: install, build, then run the main job on the built-in default
# (for now: plan every task instance with the SSD cost and print a table). Extra arguments go
# to `stylecost demo`.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/tools/bootstrap.sh"
exec "${STYLECOST_BUILD_DIR:-$ROOT/build}/tools/stylecost" demo -o "$ROOT/out/demo" "$@"
