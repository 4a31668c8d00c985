#!/usr/bin/env bash
# `make fuzz`: every libFuzzer target in tests/fuzz for FUZZ_SECONDS (default 60) each, starting
# from its seed corpus (copied, so the committed seeds stay as they are). Prints executions per
# target; a crash, or an input running over 30 s (a hang), stops the run and leaves the reproducer
# in build-fuzz/findings/<target>/.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
SECONDS_PER_TARGET=${FUZZ_SECONDS:-60}
# FUZZ_BUILD: a build tree configured with HAZSIM_FUZZ=ON (make test-sanitize passes its ASan tree,
# which has the fuzz targets too); made here, without tests and benchmarks, when it does not exist.
BUILD=${FUZZ_BUILD:-build-fuzz}

tools/setup.sh analysis-packages >/dev/null
unset MAKEFLAGS MFLAGS MAKELEVEL
[ -f "$BUILD/CMakeCache.txt" ] || CC=clang-14 CXX=clang++-14 cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHAZSIM_SANITIZE=address -DHAZSIM_FUZZ=ON -DHAZSIM_BUILD_TESTS=OFF -DHAZSIM_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$BUILD" -j "$(nproc)" | grep -E 'error|warning:' || true

for corpus in tests/fuzz/corpus/*/; do
  target=$(basename "$corpus")
  work="$BUILD/corpus/$target"
  findings="$BUILD/findings/$target"
  mkdir -p "$work" "$findings"
  cp -n "$corpus"* "$work/" 2>/dev/null || true
  log="$BUILD/findings/$target.log"
  if ASAN_OPTIONS=detect_leaks=1 "$BUILD/tests/fuzz/${target}_fuzz" -max_total_time="$SECONDS_PER_TARGET" -timeout=30 \
       -artifact_prefix="$findings/" -print_final_stats=1 "$work" >"$log" 2>&1; then
    printf '%-16s %10s executions in %s s, corpus %s files\n' "$target" \
      "$(grep -oP 'stat::number_of_executed_units:\s*\K[0-9]+' "$log")" "$SECONDS_PER_TARGET" "$(ls "$work" | wc -l)"
  else
    echo "$target: FINDING — see $log and $findings/"
    tail -30 "$log"
    exit 1
  fi
done
