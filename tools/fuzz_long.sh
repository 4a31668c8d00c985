#!/usr/bin/env bash
# `make fuzz-long`: the long fuzz campaign. Every libFuzzer target in tests/fuzz runs from its seed
# corpus until FUZZ_RUNS executions (default 10⁷) or FUZZ_CPU_SECONDS of CPU time (default 7200: two
# CPU-hours), whichever comes first, FUZZ_JOBS targets at a time (default: the cores). The CPU budget
# is kept by this script (libFuzzer's own -max_total_time is wall time, which a busy machine or more
# targets than cores would turn into much less CPU time): it interrupts a target whose CPU time has
# reached the budget, and libFuzzer prints its final statistics. FUZZ_MAX_SECONDS (default 43200) only
# bounds the wall time. Then the inputs that raised coverage are merged, minimised, into
# tests/fuzz/corpus/<target>/ (libFuzzer's -merge=1 keeps only those that add coverage to the
# committed seeds; with -use_counters=0 -use_cmp=0 coverage means the edges reached, not how often
# nor which comparisons were made, so that a few hundred inputs stand for the campaign rather than
# thousands), and a table gives per target the executions, the wall and CPU time, the coverage
# (libFuzzer's `cov` edges and `ft` features) before and after, the inputs added and the findings. A
# finding (a crash, a leak, or an input running over 30 s) is kept in build-fuzz/findings/<target>/
# and makes the campaign fail.
# FUZZ_TARGETS="a b" runs only those targets (default: every directory of tests/fuzz/corpus);
# FUZZ_MERGE_ONLY=1 skips the fuzzing and merges a previous campaign's corpora again;
# FUZZ_SKIP_BUILD=1 fuzzes the targets as they are built (while the sources change under them).
# A campaign starts from the committed corpus, so a second one with a smaller FUZZ_CPU_SECONDS
# continues the first.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
RUNS=${FUZZ_RUNS:-10000000}
CPU_SECONDS=${FUZZ_CPU_SECONDS:-7200}
MAX_SECONDS=${FUZZ_MAX_SECONDS:-43200}
JOBS=${FUZZ_JOBS:-$(nproc)}
BUILD=${FUZZ_BUILD:-build-fuzz}
CAMPAIGN="$BUILD/campaign"

tools/setup.sh analysis-packages >/dev/null
unset MAKEFLAGS MFLAGS MAKELEVEL
[ -f "$BUILD/CMakeCache.txt" ] || CC=clang-14 CXX=clang++-14 cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHAZSIM_SANITIZE=address -DHAZSIM_FUZZ=ON -DHAZSIM_BUILD_TESTS=OFF -DHAZSIM_BUILD_BENCHMARKS=OFF >/dev/null
[ "${FUZZ_SKIP_BUILD:-0}" = 1 ] || cmake --build "$BUILD" -j "$(nproc)" | grep -E 'error|warning:' || true
mkdir -p "$CAMPAIGN"

# coverage TARGET DIR: "cov ft" of a run over DIR without fuzzing (libFuzzer's INITED line).
coverage() {
  ASAN_OPTIONS=detect_leaks=0 "$BUILD/tests/fuzz/$1_fuzz" -runs=0 "$2" 2>&1 |
    awk '/INITED/ { for (i = 1; i < NF; i++) { if ($i == "cov:") c = $(i + 1); if ($i == "ft:") f = $(i + 1) } }
         END { print (c == "" ? 0 : c), (f == "" ? 0 : f) }'
}

# merge TARGET SEEDS CORPUS: the inputs of CORPUS that reach edges SEEDS does not, into SEEDS.
merge() {
  ASAN_OPTIONS=detect_leaks=0 "$BUILD/tests/fuzz/$1_fuzz" -merge=1 -use_counters=0 -use_cmp=0 "$2" "$3" \
    >"$CAMPAIGN/$1/merge.log" 2>&1
}

# within_cpu_budget MARKER COMMAND…: runs COMMAND, interrupting it (SIGINT) once its CPU time has
# reached CPU_SECONDS, and then creating MARKER. libFuzzer exits 72 when interrupted.
within_cpu_budget() {
  local marker=$1 ticks pid used
  shift
  ticks=$(getconf CLK_TCK)
  "$@" &
  pid=$!
  # /proc/PID/stat fields 14 and 15: user and system time of the process (all its threads), in ticks.
  while used=$(awk -v t="$ticks" '{ print int(($14 + $15) / t) }' "/proc/$pid/stat" 2>/dev/null); do
    if [ "$used" -ge "$CPU_SECONDS" ]; then
      touch "$marker"
      kill -INT "$pid" 2>/dev/null || true
      break
    fi
    sleep 5
  done
  wait "$pid"
}

# campaign TARGET: fuzz, then merge what raised coverage into the seeds; one summary line in
# $CAMPAIGN/TARGET.row.
campaign() {
  if [ "$MERGE_ONLY" = 1 ]; then
    local files_before
    files_before=$(ls "tests/fuzz/corpus/$1" | wc -l)
    merge "$1" "tests/fuzz/corpus/$1" "$CAMPAIGN/$1/corpus"
    echo "$1: $(( $(ls "tests/fuzz/corpus/$1" | wc -l) - files_before )) inputs merged" >&2
    return 0
  fi
  local target=$1 seeds="tests/fuzz/corpus/$1" work="$CAMPAIGN/$1/corpus" findings="$BUILD/findings/$1"
  local log="$CAMPAIGN/$1/fuzz.log" status=0 started ended
  rm -rf "$CAMPAIGN/$1"
  mkdir -p "$work" "$findings"
  cp "$seeds"/* "$work/"
  read -r cov_before ft_before < <(coverage "$target" "$seeds")
  local files_before
  files_before=$(ls "$seeds" | wc -l)
  started=$EPOCHREALTIME
  # bash's `time` gives the CPU time the target really had.
  local TIMEFORMAT='%U %S' spent="$CAMPAIGN/$1/cpu-budget-spent"
  { time within_cpu_budget "$spent" env ASAN_OPTIONS=detect_leaks=1 "$BUILD/tests/fuzz/${target}_fuzz" \
    -runs="$RUNS" -max_total_time="$MAX_SECONDS" -timeout=30 -artifact_prefix="$findings/" -print_final_stats=1 \
    "$work" >"$log" 2>&1 || status=$?; } 2>"$CAMPAIGN/$1/cpu"
  ended=$EPOCHREALTIME
  if [ "$status" -eq 72 ] && [ -e "$spent" ]; then
    status=0 # interrupted by the budget, not a finding
  fi
  local executions finding=none
  executions=$(grep -oP 'stat::number_of_executed_units:\s*\K[0-9]+' "$log" || echo 0)
  if [ "$status" -ne 0 ]; then
    finding=$(ls "$findings" | head -1)
  else
    merge "$target" "$seeds" "$work"
  fi
  read -r cov_after ft_after < <(coverage "$target" "$seeds")
  printf '| %s | %s | %.0f | %.0f | %s → %s | %s → %s | %s | %s |\n' "$target" "$executions" \
    "$(awk -v a="$started" -v b="$ended" 'BEGIN { print b - a }')" "$(awk '{ print $1 + $2 }' "$CAMPAIGN/$1/cpu")" "$cov_before" "$cov_after" "$ft_before" "$ft_after" \
    "$(( $(ls "$seeds" | wc -l) - files_before ))" "$finding" >"$CAMPAIGN/$1.row"
  return "$status"
}
export -f campaign coverage merge within_cpu_budget
MERGE_ONLY=${FUZZ_MERGE_ONLY:-0}
export BUILD CAMPAIGN RUNS CPU_SECONDS MAX_SECONDS MERGE_ONLY

targets=${FUZZ_TARGETS:-$(for corpus in tests/fuzz/corpus/*/; do basename "$corpus"; done)}
status=0
printf '%s\n' $targets | xargs -P "$JOBS" -I{} bash -c 'campaign {}' || status=$?
echo "| target | executions | seconds | CPU seconds | coverage (cov) | features (ft) | inputs added | finding |"
echo "| --- | ---: | ---: | ---: | --- | --- | ---: | --- |"
for target in $targets; do cat "$CAMPAIGN/$target.row" 2>/dev/null || true; done
[ "$status" -eq 0 ] || echo "fuzz-long: a finding; its reproducer is in $BUILD/findings/<target>/, the log in $CAMPAIGN/<target>/fuzz.log"
exit "$status"
