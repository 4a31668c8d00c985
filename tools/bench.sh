#!/usr/bin/env bash
# `make bench`: measurements that are too slow or too noisy for tests. Numbers are reported, never
# asserted; compare ratios within one run (the machines are shared).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD="${HAZSIM_BUILD_DIR:-$ROOT/build}"
cd "$ROOT"

echo "== Embedding store, loaded by a fresh process (target: under 1 s)"
for run in 1 2 3; do "$BUILD/hazsim" data info --embeddings | grep 'loaded in'; done

echo "== Data loading, repeated in one process (Google Benchmark)"
"$BUILD/bench/hazsim_bench" --benchmark_min_time=1
