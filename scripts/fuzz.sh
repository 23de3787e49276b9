#!/usr/bin/env bash
# Fuzzes every input format: builds the libFuzzer targets of tests/fuzz with
# clang (ASan + UBSan, in build-fuzz/), seeds each from tests/data/fuzz/<target>/
# (and the shipped weights for `model`), runs each for SECONDS, and prints one
# JSON line per target: executions, coverage, corpus, and what was found.
# A benchmark-style script, not part of ctest. Any input that fails is left in
# build-fuzz/artifacts/<target>/; copy it to tests/data/fuzz/<target>/ as
# regression-<what> once fixed, and ctest's fuzz_replay_<target> keeps it fixed.
#
# Usage: scripts/fuzz.sh [SECONDS=600] [--jobs J] [--targets a,b,...] [--build DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=600 jobs=$(nproc) build=$root/build-fuzz
targets=(mesh episodes demos agent_config run_dir_resume sim_config model)
while [ $# -gt 0 ]; do
  case $1 in
    --jobs) jobs=$2; shift 2 ;;
    --targets) IFS=, read -r -a targets <<< "$2"; shift 2 ;;
    --build) build=$2; shift 2 ;;
    *[!0-9]*) echo "fuzz: unknown argument '$1'" >&2; exit 2 ;;
    *) seconds=$1; shift ;;
  esac
done

bash "$root/scripts/install-deps.sh"
if ! command -v clang++ > /dev/null; then
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -q && "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends clang
fi
mkdir -p "$build"
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DNAVBENCH_FUZZ=ON \
  -DNAVBENCH_BUILD_TESTS=OFF -DNAVBENCH_PYTHON=OFF -DNAVBENCH_WITH_MPI=OFF > "$build/configure.log"
cmake --build "$build" -j "$(nproc)" --target "${targets[@]/#/fuzz_}"

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:symbolize=1
export LSAN_OPTIONS=suppressions=$root/scripts/sanitizers/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1

run_target() {
  local t=$1 corpus=$build/corpus/$1 artifacts=$build/artifacts/$1/
  rm -rf "$artifacts"
  mkdir -p "$corpus" "$artifacts"
  if [ "$t" = model ]; then  # the weight files, behind their selector bytes (fuzz_model.cpp's kFiles)
    for pair in "4 feudalnav-cpu/hlm/imitator.pt" "5 feudalnav-cpu/worker-cl/worker.pt"; do
      set -- $pair
      { printf "\\x0$1"; cat "$root/models/$2"; } > "$corpus/seed-weights-$1"
    done
  fi
  # The first directory gathers new inputs; the committed seeds are read only.
  local rc=0 t0=$SECONDS
  "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=4096 -print_final_stats=1 \
    -artifact_prefix="$artifacts" "$corpus" "$root/tests/data/fuzz/$t" > "$build/fuzz_$t.log" 2>&1 || rc=$?
  local log=$build/fuzz_$t.log ran=$((SECONDS - t0))
  local execs cov crashes timeouts ooms leaks
  execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo 0)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo 0)
  crashes=$(find "$artifacts" -name 'crash-*' | wc -l)
  timeouts=$(find "$artifacts" -name 'timeout-*' | wc -l)
  ooms=$(find "$artifacts" -name 'oom-*' | wc -l)
  leaks=$(find "$artifacts" -name 'leak-*' | wc -l)
  local reports
  reports=$(grep -c 'ERROR: AddressSanitizer\|runtime error:\|ERROR: LeakSanitizer' "$log" || true)
  # A target that exits non-zero without leaving an input behind failed to start or to finish.
  local other=0
  [ "$rc" -ne 0 ] && [ "$(find "$artifacts" -type f | wc -l)" -eq 0 ] && other=1
  [ "${execs:-0}" -eq 0 ] && other=1
  printf '{"target": "%s", "seconds": %s, "executions": %s, "coverage": %s, "corpus": %s, "crashes": %s, "hangs": %s, "ooms": %s, "leaks": %s, "sanitizer_reports": %s, "other_failures": %s, "log": "%s"}\n' \
    "$t" "$ran" "${execs:-0}" "${cov:-0}" "$(find "$corpus" -type f | wc -l)" "$crashes" "$timeouts" "$ooms" \
    "$leaks" "$reports" "$other" "$log"
}

# Targets run --jobs at a time.
running=0
for t in "${targets[@]}"; do
  run_target "$t" > "$build/fuzz_$t.json" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n || true
    running=$((running - 1))
  fi
done
wait
status=0
for t in "${targets[@]}"; do
  cat "$build/fuzz_$t.json"
  grep -q '"crashes": 0, "hangs": 0, "ooms": 0, "leaks": 0, "sanitizer_reports": 0, "other_failures": 0' \
    "$build/fuzz_$t.json" || status=1
done
exit $status
