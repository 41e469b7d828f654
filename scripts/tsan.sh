#!/usr/bin/env bash
# ThreadSanitizer over the parts that run threads beside the game: the frame writer (PNGs
# encoded on a thread of their own) and the interrupt thread that removes a run's
# temporaries. Builds only their tests. Usage: scripts/tsan.sh [BUILD_DIR (build-tsan)]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-tsan}
tests=(frame_sink_test output_plan_test)
STICKY_TARGETS="${tests[*]}" scripts/setup.sh "$build" -DSTICKY_TSAN=ON \
  -DSTICKY_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
# a report fails the run; setarch -R: GCC 12's TSan cannot map its shadow under the kernel's
# full address randomisation
export TSAN_OPTIONS="halt_on_error=1 exitcode=66 second_deadlock_stack=1"
for t in "${tests[@]}"; do
  setarch "$(uname -m)" -R "$build/bin/$t" --gtest_brief=1
done
echo "tsan: ${tests[*]} clean"
