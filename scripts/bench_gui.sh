#!/usr/bin/env bash
# The window's frame rate and its real-time keeping (docs/program.md "`gui`", RESULTS.md section
# 8), under Xvfb with llvmpipe at 1280x720, the default panels open: the circle with an empty
# memory, then with 20,000 prototypes shown (a memory bench_render fills and saves), then
# about 60 s of frames to compare the simulated time with the wall clock's, then 20 s of
# orbiting with the 20,000 prototypes shown.
# Usage: scripts/bench_gui.sh [BUILD_DIR]   (a Release build with STICKY_BUILD_BENCH)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
for tool in "$build/bin/sticky-hands" "$build/bin/bench_render"; do
  [ -x "$tool" ] || { echo "bench_gui: $tool is not built (scripts/setup.sh $build)" >&2; exit 2; }
done
command -v xvfb-run > /dev/null || { echo "bench_gui: xvfb-run is not installed (apt-get install xvfb)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build/bin/bench_render" --save-memory "$work/m20k.bin" > /dev/null
run() {
  xvfb-run -a -s "-screen 0 1280x800x24" "$build/bin/sticky-hands" gui --scenario circle \
    --no-settings "$@"
}
echo "# empty memory, 600 frames"
run --smoke-frames 600
echo "# 20000 prototypes shown, 600 frames"
run --load-memory "$work/m20k.bin" --smoke-frames 600
echo "# real-time keeping: 4200 frames (about 60 s at 70 fps), 20000 prototypes shown"
run --load-memory "$work/m20k.bin" --smoke-frames 4200
# orbiting: the camera turned all the time by a right drag through the X server (xdotool),
# 20000 prototypes shown; the JSON's fps is the run's (the drag takes all but its first second)
if command -v xdotool > /dev/null; then
  echo "# orbiting with 20000 prototypes shown, 20 s"
  exec 3> "$work/display"
  Xvfb -displayfd 3 -screen 0 1280x800x24 -nolisten tcp 2> /dev/null &
  xvfb=$!
  trap 'kill $xvfb 2> /dev/null; rm -rf "$work"' EXIT
  for _ in $(seq 100); do [ -s "$work/display" ] && break; sleep 0.1; done
  export DISPLAY=":$(cat "$work/display")"
  "$build/bin/sticky-hands" gui --scenario circle --no-settings --load-memory "$work/m20k.bin" \
    --seconds 20 > "$work/orbit.json" &
  gui=$!
  xdotool search --sync --name sticky-hands > /dev/null
  xdotool mousemove 640 200 mousedown 3
  end=$((SECONDS + 18))
  while [ $SECONDS -lt $end ] && kill -0 $gui 2> /dev/null; do
    for x in $(seq 640 8 880) $(seq 880 -8 400) $(seq 400 8 640); do
      xdotool mousemove "$x" 200
      sleep 0.01
    done
  done
  xdotool mouseup 3 || true
  wait $gui
  cat "$work/orbit.json"
else
  echo "bench_gui: xdotool is not installed (apt-get install xdotool): the orbit is not measured" >&2
fi
