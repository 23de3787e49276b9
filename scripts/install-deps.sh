#!/usr/bin/env bash
# Installs every Debian package navbench builds, tests and runs with.
# Idempotent and non-interactive; run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake pkg-config git ninja-build ccache
  libgtest-dev libgmock-dev
  libbullet-dev
  libopencv-dev
  libeigen3-dev
  libassimp-dev
  libegl-dev libgl-dev libgles-dev libegl1-mesa-dev libgl1-mesa-dri libegl-mesa0
  libompl-dev libboost-system-dev libboost-filesystem-dev libboost-serialization-dev
  nlohmann-json3-dev libyaml-cpp-dev libcli11-dev libfmt-dev
  libpolyclipping-dev
  libtorch-dev
  zlib1g-dev libpng-dev
  libopenblas0-openmp
  pybind11-dev python3-dev python3-numpy python3-pytest
  python3-torch
  chromium
  libopenmpi-dev openmpi-bin
)

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
