#!/usr/bin/env bash
# The main job: set up, build, and then
# - where a display exists (DISPLAY or WAYLAND_DISPLAY set, and a window opens): the game in
#   a window (`sticky-hands gui`, the taught circle);
# - otherwise the paper's session headless (the robot learns the partner's circling while the
#   partner drifts it, 300 simulated seconds) with a picture a simulated second, then the
#   paper's Fig. 6 drawn from the memory it saved; it prints where the outputs are.
# STICKY_RUN_SECONDS=S shortens the headless session (a quick look; the default is the
# scenario's 300 s). Any arguments are passed to sticky-hands instead:
# scripts/run.sh gui --demo, scripts/run.sh play --scenario let-go, scripts/run.sh demo.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build >&2
if [ "$#" -gt 0 ]; then
  exec build/bin/sticky-hands "$@"
fi

if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  # exit code 2 with no arguments: no window could be opened (it said why in one line)
  rc=0
  build/bin/sticky-hands gui || rc=$?
  [ "$rc" -ne 2 ] && exit "$rc"
  echo "run.sh: no window; playing the paper's session headless instead" >&2
fi

out=out/paper-session
mkdir -p "$out"  # play checks the memory file's folder before it runs
seconds=()
[ -n "${STICKY_RUN_SECONDS:-}" ] && seconds=(--seconds "$STICKY_RUN_SECONDS")
build/bin/sticky-hands play --scenario paper-session --out "$out" "${seconds[@]}" \
  --frames 1 --save-memory "$out/memory.bin"
build/bin/sticky-hands render --load-memory "$out/memory.bin" --out "$out/fig6.png"
frames=$(find "$out/frames" -name '*.png' | wc -l)
cat >&2 <<EOF
run.sh: the outputs are in $out/:
  summary.json     the session's figures (printed above)
  log.csv          the game at 10 Hz
  frames/          $frames pictures, one a simulated second (00000.png ...)
  memory.bin       the learner's memory at the end (sticky-hands gui --load-memory $out/memory.bin)
  fig6.png         the memory drawn like the paper's Fig. 6 (front and side views)
EOF
