#!/usr/bin/env bash
# Runs every test on a fresh machine: installs dependencies, configures,
# builds, runs ctest.
#
# Usage: scripts/test.sh [build-dir]                 the Release build, every test
#        scripts/test.sh --sanitize [--ci] [build-dir]
#   --sanitize: an ASan + UBSan build (default build-asan/) of everything but
#   the torch, Python and MPI targets (their libraries are not instrumented,
#   and the torch tests would take hours), every test of it run with leak
#   detection on. Any sanitizer report fails its test. Leaks of the GL driver
#   are suppressed by scripts/sanitizers/lsan.supp, nothing of navbench's.
#   --ci: only the test programs listed in scripts/sanitizers/ci-tests.txt
#   (the libraries' own tests and the fuzz replays), to keep CI short.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
sanitize=0 ci=0 build=
while [ $# -gt 0 ]; do
  case $1 in
    --sanitize) sanitize=1; shift ;;
    --ci) ci=1; shift ;;  # with --sanitize only
    -*) echo "test.sh: unknown option '$1'" >&2; exit 2 ;;
    *) build=$1; shift ;;
  esac
done
[ "$ci" = 0 ] || [ "$sanitize" = 1 ] || { echo "test.sh: --ci goes with --sanitize" >&2; exit 2; }
bash "$root/scripts/install-deps.sh"
jobs=$(nproc)
# ctest -j runs tests side by side, so libtorch's OpenMP threads outnumber
# the free cores; spinning at each barrier they then wait for a thread that
# is not running. Passive waiting (results do not depend on it) took the
# quick retrain pipeline from 653 to 195 s beside a process holding one of
# two cores.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}

if [ "$sanitize" = 0 ]; then
  build=${build:-$root/build}
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
  cmake --build "$build" -j "$jobs"
  ctest --test-dir "$build" --output-on-failure -j "$jobs"
  exit
fi

# --ci builds apart (build-asan-ci/): a full build's test lists would otherwise run in it.
if [ "$ci" = 1 ]; then build=${build:-$root/build-asan-ci}; else build=${build:-$root/build-asan}; fi
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DNAVBENCH_SANITIZE=address,undefined \
  -DNAVBENCH_WITH_TORCH=OFF -DNAVBENCH_PYTHON=OFF -DNAVBENCH_WITH_MPI=OFF
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:check_initialization_order=1
export LSAN_OPTIONS=suppressions=$root/scripts/sanitizers/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
# LeakSanitizer's stop-the-world tracer now and then segfaults at a
# process's exit on a loaded machine ("Tracer caught signal 11", "LeakSanitizer
# has encountered a fatal error": google/sanitizers#1353) after the test
# passed. When that is all that failed (no sanitizer report, no failed
# assertion), the failed tests run once more; anything else fails the run.
ctest_sanitized() {
  local log=$build/ctest-sanitize.log rc=0
  set +e
  ctest --test-dir "$build" --output-on-failure -j "$jobs" "$@" 2>&1 | tee "$log"
  rc=${PIPESTATUS[0]}
  set -e
  [ "$rc" = 0 ] && return 0
  if grep -q 'LeakSanitizer has encountered a fatal error' "$log" &&
     ! grep -Eq 'ERROR: (AddressSanitizer|LeakSanitizer: detected)|runtime error:|\[  FAILED  \]' "$log"; then
    echo "test.sh: only LeakSanitizer's tracer crashed; rerunning the failed tests once" >&2
    ctest --test-dir "$build" --output-on-failure --rerun-failed
    return
  fi
  return "$rc"
}
if [ "$ci" = 0 ]; then
  cmake --build "$build" -j "$jobs"
  ctest_sanitized
  exit
fi
mapfile -t targets < <(sed 's/#.*//; s/[[:space:]]//g' "$root/scripts/sanitizers/ci-tests.txt" | grep -v '^$')
[ ${#targets[@]} -gt 0 ] || { echo "test.sh: scripts/sanitizers/ci-tests.txt lists no programs" >&2; exit 2; }
cmake --build "$build" -j "$jobs" --target "${targets[@]}"
# Not part of this run: the tests of programs left unbuilt (ctest names them
# <target>_NOT_BUILT), fuzz replays not listed, and the data fixtures when
# the CLI that makes them is not listed.
skip='_NOT_BUILT$'
for t in $(sed -n 's/^navbench_fuzz_target(\([a-z_]*\).*/\1/p' "$root/tests/fuzz/CMakeLists.txt"); do
  grep -qx "fuzz_replay_$t" < <(printf '%s\n' "${targets[@]}") || skip="$skip|^fuzz_replay_$t\$"
done
grep -qx navbench < <(printf '%s\n' "${targets[@]}") || skip="$skip|^(demos|eval)_quick_data\$"
ctest_sanitized -E "$skip"
