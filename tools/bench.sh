#!/usr/bin/env bash
# `make bench`: measurements that are too slow or too noisy for tests. Numbers are reported, never
# asserted; compare ratios within one run (the machines are shared).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD="${HAZSIM_BUILD_DIR:-$ROOT/build}"
RESULTS="${HAZSIM_RESULTS:-results}"
cd "$ROOT"

echo "== Embedding store, loaded by a fresh process (target: under 1 s)"
for run in 1 2 3; do "$BUILD/hazsim" data info --embeddings | grep 'loaded in'; done

echo
echo "== The whole make-experiment sweep (scenarios/iros22.toml, 64 cells × 1000 runs) on $(nproc) cores"
echo "   target: ≤ 2 s wall once the perception caches exist; wall = the whole process (loading, sweep, writing)"
if [ -f "$RESULTS/perception/language_cache.h5" ] && [ -f "$RESULTS/perception/vision_cache.h5" ]; then
  OUT=$(mktemp -d)
  for run in 1 2 3; do
    start=$EPOCHREALTIME
    "$BUILD/hazsim" sweep scenarios/iros22.toml --out "$OUT" --quiet | grep '^simulated'
    end=$EPOCHREALTIME
    awk -v a="$start" -v b="$end" 'BEGIN { printf "   wall time of the whole command: %.3f s\n", b - a }'
  done
  rm -rf "$OUT"
else
  echo "   skipped: no perception caches in $RESULTS/perception (run make experiment first)"
fi

echo
echo "== Data loading and replanning, repeated in one process (Google Benchmark)"
"$BUILD/bench/hazsim_bench" --benchmark_min_time=1
