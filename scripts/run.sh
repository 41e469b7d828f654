#!/usr/bin/env bash
# The main job: set up, build, and play the paper's session headless (the robot learns the
# partner's circling while the partner drifts it, 300 simulated seconds). Any arguments are
# passed to sticky-hands instead: scripts/run.sh play --scenario let-go, scripts/run.sh demo.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build >&2
if [ "$#" -eq 0 ]; then
  exec build/bin/sticky-hands play --scenario paper-session --out out/paper-session
fi
exec build/bin/sticky-hands "$@"
