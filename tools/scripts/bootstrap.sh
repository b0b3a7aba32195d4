#!/usr/bin/env bash
# Installs missing Debian packages (apt, as root or through sudo), then configures and builds.
# Idempotent: quiet and fast when nothing is missing and nothing changed.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${STYLECOST_BUILD_DIR:-$ROOT/build}"
PACKAGES=(build-essential cmake ccache pkg-config libeigen3-dev libmujoco-dev
  coinor-libipopt-dev liblapack-dev libfcl-dev libyaml-cpp-dev catch2 libcli11-dev nlohmann-json3-dev
  libosmesa6-dev libavcodec-dev libavformat-dev libswscale-dev libavutil-dev libpng-dev
  python3 python3-matplotlib python3-scipy libsqlite3-dev libcpp-httplib-dev libtinyxml2-dev
  pybind11-dev python3-dev python3-numpy
  )
# The test suite also drives the web pages in headless Chromium (Selenium + ChromeDriver),
# runs a sweep under a real one-node Slurm (slurm-wlm, munge; tests/sweep/slurm_test.sh) and
# tests the Python module with pytest, checks the ANOVA against statsmodels, runs the study
# behind nginx (tools/deploy/); .ci/run fuzzes with clang-14 and libFuzzer (tools/fuzz/fuzz.sh).
if [ "${1:-}" = "--tests" ]; then PACKAGES+=(chromium chromium-driver python3-selenium slurm-wlm munge
  python3-pytest python3-statsmodels nginx clang-14 libfuzzer-14-dev); fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# npm vendors three.js for the studio's 3D view at build time (tools/studio/). A machine may
# have Node.js from elsewhere with its own npm: only a missing npm command is installed.
command -v npm >/dev/null 2>&1 || missing+=(npm)
if [ ${#missing[@]} -gt 0 ]; then
  echo "stylecost: installing ${missing[*]}" >&2
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  # STYLECOST_CMAKE_ARGS: more configure flags for a new build directory (.ci/run: the MUMPS build).
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release ${STYLECOST_CMAKE_ARGS:-} >/dev/null
fi
cmake --build "$BUILD" -j"$(nproc)" -- --no-print-directory 2>&1 | { grep -v -E '^\[|^Consolidate|^Built target|Scanning|Building|Linking' || true; }
test "${PIPESTATUS[0]}" -eq 0
