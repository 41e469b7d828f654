#!/usr/bin/env bash
# All tests: set up, build (Release, or the folder and cmake arguments given), run ctest.
# Usage: scripts/test.sh [BUILD_DIR] [extra cmake arguments...]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
scripts/setup.sh "$@"
ctest --test-dir "$build" --output-on-failure -j2 --timeout 600
