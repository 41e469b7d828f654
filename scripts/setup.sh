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
  ffmpeg)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: missing packages and not root; install them with apt-get first" >&2
    exit 1
  fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
fi

build=${1:-build}
shift || true
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build" -j2
