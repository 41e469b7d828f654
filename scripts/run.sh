#!/usr/bin/env bash
# The main job: set up, build, and run the learner demo on a built-in trajectory.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build >&2
exec build/bin/sticky-hands demo "$@"
