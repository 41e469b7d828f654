#!/usr/bin/env bash
# Builds the libFuzzer programs (clang-14, ASan + UBSan) and runs each for SECONDS, starting
# from its corpus (tests/fuzz/corpus/NAME and regressions/NAME). Fails on a crash, a leak or a
# timeout, naming the input it saved; that input then goes into tests/fuzz/regressions/NAME.
# Usage: scripts/fuzz.sh [SECONDS (60)] [BUILD_DIR (build-fuzz)]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
build=${2:-build-fuzz}

. scripts/install_packages.sh
install_packages cmake make pkg-config clang-14 libfuzzer-14-dev g++ \
  libeigen3-dev nlohmann-json3-dev libtomlplusplus-dev \
  libbullet-dev libbullet-extras-dev liburdfdom-dev libtinyxml-dev libconsole-bridge-dev

# only the engine's libraries and the five programs: no app, no tests
CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSTICKY_FUZZ=ON -DSTICKY_BUILD_TESTS=OFF -DSTICKY_BUILD_BENCH=OFF -DSTICKY_BUILD_APP=OFF \
  >/dev/null
targets=(${FUZZ_TARGETS:-csv scenario params memory urdf})
if ! cmake --build "$build" -j2 --target "${targets[@]/#/fuzz_}" >"$build/build.log" 2>&1; then
  tail -30 "$build/build.log"
  exit 1
fi

# one target per core: two at a time, each its full SECONDS
run_target() {
  local t=$1 work="$build/fuzz-run/$1"
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/artifacts"
  cp tests/fuzz/corpus/"$t"/* "$work/corpus/"
  find tests/fuzz/regressions/"$t" -type f ! -name .gitkeep -exec cp {} "$work/corpus/" \;
  # inputs up to 128 KiB: long enough for the nesting and size bounds to be reached
  if "$build/bin/fuzz_$t" "$work/corpus" -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=2048 -max_len=131072 -print_final_stats=1 \
      -artifact_prefix="$work/artifacts/" >"$work/log.txt" 2>&1; then
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/log.txt" | grep -o '[0-9]*$')
    echo "fuzz $t: ${runs:-?} executions in $seconds s, no defect" >"$work/result.txt"
  else
    {
      echo "fuzz $t: DEFECT; the input is in $work/artifacts/ (add it to tests/fuzz/regressions/$t/):"
      grep -E "ERROR|fuzz $t:|SUMMARY|Test unit written" "$work/log.txt" | head -8
    } >"$work/result.txt"
  fi
}

for t in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge 2 ]; do wait -n || true; done
  run_target "$t" &
done
wait
# the verdict from each target's result (a reaped job's exit status is not kept)
status=0
for t in "${targets[@]}"; do
  result="$build/fuzz-run/$t/result.txt"
  if [ -f "$result" ]; then cat "$result"; else echo "fuzz $t: DEFECT; it ended without a result"; fi
  grep -q "no defect" "$result" 2>/dev/null || status=1
done
exit $status
