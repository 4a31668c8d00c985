#!/usr/bin/env bash
# `make test-sanitize`: the whole ctest suite under AddressSanitizer + UndefinedBehaviorSanitizer,
# the multi-threaded tests under ThreadSanitizer, and a short smoke run of every fuzz target.
# All three builds use clang-14: TSan needs LLVM's libomp with its Archer tool to understand
# OpenMP (GCC's libgomp is not instrumented, so TSan would report its barriers as races).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
JOBS=${JOBS:-$(nproc)}
# Tests that run threads carry one of these words in their name.
THREADED_TESTS=${HAZSIM_THREADED_TESTS:-'Parallel|Threads|CrossValidation|WriteBehind|BlockScheduler'}

tools/setup.sh analysis-packages
unset MAKEFLAGS MFLAGS MAKELEVEL

configure() { # configure DIR SANITIZER [extra cmake args]
  local dir=$1 sanitizer=$2
  shift 2
  [ -f "$dir/CMakeCache.txt" ] || CC=clang-14 CXX=clang++-14 cmake -S . -B "$dir" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHAZSIM_SANITIZE="$sanitizer" "$@" >/dev/null
  # The build log is kept whole; its errors and warnings are shown, and a failed build stops here
  # (ctest would otherwise report every test "not built" and hide the compiler's message).
  if ! cmake --build "$dir" -j "$JOBS" >"$dir/build.log" 2>&1; then
    grep -E -A6 'error' "$dir/build.log" | head -80
    echo "sanitize: the $sanitizer build in $dir failed (whole log: $dir/build.log)" >&2
    exit 1
  fi
  grep -E 'warning:' "$dir/build.log" || true
}

echo "== ASan + UBSan: the whole suite"
# The same tree builds the fuzz targets (coverage instrumentation does not change what the tests
# check), so the fuzz smoke run below needs no third build.
configure build-asan address -DHAZSIM_FUZZ=ON -DHAZSIM_BUILD_BENCHMARKS=OFF
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:check_initialization_order=1 \
UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan -j "$JOBS" --output-on-failure -E '^python\.regression_test$'
# (The regression sweep compares exact counts made by GCC's build in `make test`; here it would
# only rebuild the real language cache slowly under ASan with another compiler's rounding.)

echo "== TSan: the multi-threaded tests ($THREADED_TESTS)"
configure build-tsan thread -DHAZSIM_BUILD_BENCHMARKS=OFF
# ignore_noninstrumented_modules: libomp itself is not instrumented; without it TSan reports its
# thread start-up (pthread_mutex_init vs lock) as a race, at random (Archer asks for the option).
OMP_TOOL_LIBRARIES=/usr/lib/llvm-14/lib/libarcher.so OMP_NUM_THREADS=2 \
TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:ignore_noninstrumented_modules=1 \
  ctest --test-dir build-tsan -R "$THREADED_TESTS" --output-on-failure

echo "== Fuzz smoke (${FUZZ_SMOKE_SECONDS:-5} s per target)"
FUZZ_BUILD=build-asan FUZZ_SECONDS=${FUZZ_SMOKE_SECONDS:-5} tools/fuzz.sh
