#!/usr/bin/env bash
# Installs what the build needs (Debian 12, as root), configures and builds.
# Usage: scripts/setup.sh [BUILD_DIR] [extra cmake arguments...]
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake g++ make pkg-config python3
  libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev
  nlohmann-json3-dev libtomlplusplus-dev libnanoflann-dev
  libbullet-dev libbullet-extras-dev liburdfdom-dev libtinyxml-dev libconsole-bridge-dev
  liborocos-kdl-dev libpng-dev
  libepoxy-dev libegl-dev libegl1-mesa-dev libgl-dev libgl1-mesa-dri libstb-dev libimgui-dev
  libglfw3-dev xvfb xdotool
  ffmpeg
  slurm-wlm munge)

. scripts/install_packages.sh
install_packages "${packages[@]}"

build=${1:-build}
shift || true
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
# STICKY_TARGETS="a b": only those targets (a sanitizer pass builds what it runs)
cmake --build "$build" -j2 ${STICKY_TARGETS:+--target $STICKY_TARGETS}
