#!/usr/bin/env bash
# The main job on a fresh machine: installs dependencies, configures and
# builds Release, then runs `navbench reproduce --preset quick --out runs/quick`
# (generates the test homes and quick episodes, evaluates every baseline,
# prints the paper-layout table). Extra arguments are passed to reproduce and
# override the defaults, e.g.:
#   bash scripts/reproduce.sh --preset paper --out runs/paper
#   bash scripts/reproduce.sh --resume          # continue an interrupted run
# Environment: BUILD_DIR (default build).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
bash "$root/scripts/install-deps.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" --target navbench -j "$(nproc)"

preset=quick
out=
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --preset) preset=$2; shift 2 ;;
    --preset=*) preset=${1#--preset=}; shift ;;
    --out) out=$2; shift 2 ;;
    --out=*) out=${1#--out=}; shift ;;
    *) args+=("$1"); shift ;;
  esac
done
out=${out:-runs/$preset}
cd "$root"
exec "$build/apps/navbench" reproduce --preset "$preset" --out "$out" "${args[@]+"${args[@]}"}"
