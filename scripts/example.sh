#!/usr/bin/env bash
# The installed engine as another project sees it: installs the build's engine into a fresh
# prefix, builds examples/learner and examples/game against it with find_package(StickyHands),
# checks that the learner alone links no Bullet, and runs both. Usage:
# scripts/example.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
for example in learner game; do
  dir="$build-examples/$example"
  rm -rf "$dir"
  cmake -S "examples/$example" -B "$dir" -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
  cmake --build "$dir" -j2 >/dev/null
done
if grep -qi bullet "$build-examples/learner/CMakeFiles/learner_example.dir/link.txt"; then
  echo "example: StickyHands::learning links Bullet" >&2
  exit 1
fi
# the controller's package links the robot's model, not the Bullet world
if grep -q "StickyHands::sim\|BULLET" "$prefix/lib/cmake/StickyHands/StickyHands_control.cmake"; then
  echo "example: StickyHands::control links the Bullet world" >&2
  exit 1
fi
# a component the package does not have is refused by name
bad="$build-examples/bad"
mkdir -p "$bad"
printf 'cmake_minimum_required(VERSION 3.25)\nproject(bad LANGUAGES CXX)\nfind_package(StickyHands CONFIG REQUIRED COMPONENTS nonsense)\n' >"$bad/CMakeLists.txt"
if cmake -S "$bad" -B "$bad/build" -DCMAKE_PREFIX_PATH="$prefix" >"$bad/out" 2>&1 ||
  ! grep -q "no component 'nonsense'" "$bad/out"; then
  echo "example: a missing component was not refused by name" >&2
  exit 1
fi
"$build-examples/learner/learner_example"
"$build-examples/game/game_example" assets
