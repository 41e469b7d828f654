#!/usr/bin/env bash
# All tests: set up, build (Release, or the folder and cmake arguments given), run ctest.
# The half-hour soak sessions (label soak) are left out: `ctest --test-dir build -L soak`
# runs them, as .ci/run does (docs/testing.md). STICKY_CTEST_EXCLUDE: the labels left out
# (a ctest regex; default soak).
# Usage: scripts/test.sh [BUILD_DIR] [extra cmake arguments...]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
[ $# -gt 0 ] && shift
scripts/setup.sh "$build" -DSTICKY_BUILD_TESTS=ON "$@"
ctest --test-dir "$build" --output-on-failure -j2 --timeout 600 -LE "${STICKY_CTEST_EXCLUDE:-soak}"
