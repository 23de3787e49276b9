#!/usr/bin/env bash
# Builds the golden-hash tests with clang and runs them: homes, their
# textures and the episodes made in them must be byte-identical to GCC's
# (the hashes in the tests were recorded from GCC builds), so a clang build
# runs the same benchmark. The draws of the home generator are sequenced
# explicitly for this (scenes/Textures.cpp).
#
# Usage: scripts/check-clang.sh [build-dir]      (default build-clang/)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-clang}
bash "$root/scripts/install-deps.sh"
if ! command -v clang++ > /dev/null; then
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  "${sudo_cmd[@]}" apt-get update -q && "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends clang
fi
tests=(test_home_golden test_textures test_episode_golden)
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DNAVBENCH_WITH_TORCH=OFF -DNAVBENCH_PYTHON=OFF -DNAVBENCH_WITH_MPI=OFF
cmake --build "$build" -j "$(nproc)" --target "${tests[@]}"
for t in "${tests[@]}"; do "$build/tests/$t"; done
