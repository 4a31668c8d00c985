#!/usr/bin/env bash
# `make bench`: measurements that are too slow or too noisy for tests. Numbers are reported, never
# asserted; compare ratios within one run (the machines are shared).
#   HAZSIM_BENCH_SKLEARN=0        skip the scikit-learn reference (it takes about 10 minutes)
#   HAZSIM_BENCH_SKLEARN_FOLDS=9  also time scikit-learn's 9-fold SVM-rbf likelihood (longer still)
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD="${HAZSIM_BUILD_DIR:-$ROOT/build}"
RESULTS="${HAZSIM_RESULTS:-$ROOT/results}" # hazsim's default: results/ in the source tree
CACHE=${HAZSIM_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/hazsim}
cd "$ROOT"

echo "== Embedding store, loaded by a fresh process (target: under 1 s)"
for run in 1 2 3; do "$BUILD/hazsim" data info --embeddings | grep 'loaded in'; done

echo "== Data loading, repeated in one process (Google Benchmark)"
"$BUILD/bench/hazsim_bench" --benchmark_filter='BM_Load' --benchmark_min_time=1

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
  echo "   the same sweep on 1 and on 2 threads, 7 times each (target: 2 threads ≥ 1.8× the speed of 1 on a quiet"
  echo "   machine); the sweep's own time from its 'simulated' line, medians"
  for threads in 1 2; do
    for run in 1 2 3 4 5 6 7; do
      rm -rf "$OUT"
      "$BUILD/hazsim" sweep scenarios/iros22.toml --out "$OUT" --quiet --threads "$threads" | grep -oP '^simulated .* in \K[0-9.]+'
    done | sort -g | sed -n 4p >"$OUT.median-$threads"
  done
  awk -v one="$(cat "$OUT.median-1")" -v two="$(cat "$OUT.median-2")" \
    'BEGIN { printf "   1 thread %.3f s, 2 threads %.3f s: speed-up %.2f×\n", one, two, one / two }'
  rm -rf "$OUT" "$OUT.median-1" "$OUT.median-2"
else
  echo "   skipped: no perception caches in $RESULTS/perception (run make experiment first)"
fi

echo
echo "== Evolving hazards: iros22-spreading.toml (the authors' linear-spread smoke) and iros22-kitchen-fire.toml"
echo "   (ignition-spread) against iros22.toml, the same 64 cells × 1000 runs; target: ≥ 50 % of the static sweep's"
echo "   missions per second. CPU time (user + system) of the whole command, the three interleaved, 7 rounds each,"
echo "   medians"
if [ -f "$RESULTS/perception/language_cache.h5" ] && [ -f "$RESULTS/perception/vision_cache.h5" ]; then
  OUT=$(mktemp -d)
  scenarios="iros22 iros22-spreading iros22-kitchen-fire"
  for run in 1 2 3 4 5 6 7; do
    for scenario in $scenarios; do
      rm -rf "$OUT/$scenario"
      /usr/bin/time -f '%U %S' -o "$OUT/time" "$BUILD/hazsim" sweep "scenarios/$scenario.toml" --out "$OUT/$scenario" \
        --quiet --threads 1 >/dev/null
      awk '{ print $1 + $2 }' "$OUT/time" >>"$OUT/$scenario.cpu"
    done
  done
  for scenario in $scenarios; do sort -g "$OUT/$scenario.cpu" | sed -n 4p >"$OUT/$scenario.median"; done
  for scenario in iros22-spreading iros22-kitchen-fire; do
    awk -v name="$scenario" -v s="$(cat "$OUT/iros22.median")" -v d="$(cat "$OUT/$scenario.median")" 'BEGIN {
      printf "   %-20s %.3f CPU s against static %.3f: %.0f %% of the static missions per CPU second\n", name, d, s, 100 * s / d }'
  done
  rm -rf "$OUT"
else
  echo "   skipped: no perception caches in $RESULTS/perception (run make experiment first)"
fi

echo
echo "== Replanning: one risk-aware replan on the school and on grids (Google Benchmark)"
echo "   BM_ReplanMission*: replans recorded from missions, replayed with search = full and incremental"
replans=$(mktemp)
"$BUILD/bench/hazsim_bench" --benchmark_filter='BM_Replan' --benchmark_min_time=1 | tee "$replans"
echo "   ns per replan (CPU), full / incremental:"
awk '$1 ~ /^BM_ReplanMission/ {
       scale = $5 == "ms" ? 1e6 : $5 == "us" ? 1e3 : $5 == "s" ? 1e9 : 1
       key = $1; mode = key ~ /\/full/ ? "full" : "incremental"; sub(/\/(full|incremental)/, "", key); sub(/\/iterations:[0-9]+/, "", key)
       ns[key, mode] = $4 * scale; if (!(key in seen)) { seen[key] = 1; order[++n] = key } }
     END { for (i = 1; i <= n; ++i) { k = order[i]
             if (ns[k, "incremental"] > 0)
               printf "   %-28s full %12.0f  incremental %10.0f  ratio %8.1f\n", k, ns[k, "full"], ns[k, "incremental"],
                      ns[k, "full"] / ns[k, "incremental"] } }' "$replans"
rm -f "$replans"

echo
echo "== Replanning on recorded missions: the full and the incremental search against the benchmark's lazy D* Lite"
echo "   (hazsim bench replan: CPU time, medians over 5 rounds, ratios paired within a round)"
echo "   targets: incremental / limit ≤ 1.2× on the school, ≤ 1.5× on grids of 10^5 and 10^6 vertices; a mission"
echo "   start at 10^6 within 2× of the limit's"
for map in --school "--grid 100x100" "--grid 316x317" "--grid 1000x1000"; do
  # shellcheck disable=SC2086 # the map option and its value are two words
  "$BUILD/hazsim" bench replan $map
done

echo
tools/grid_bench.sh

echo
echo "== The planners' leaderboard, whole: every planner × modality × τ on iros22, the corridor fire, three"
echo "   families' base variants and the 23 small maps against their exact planning limit, 200 runs per"
echo "   scenario (hazsim study scenarios/leaderboard.toml; over an hour on 2 cores, of which about 15"
echo "   minutes solve the limit; finished sweeps and solved limits are reused by a second run)"
"$BUILD/hazsim" study scenarios/leaderboard.toml --out "$RESULTS/leaderboard" --quiet
/usr/bin/python3 analysis/plot_leaderboard.py "$RESULTS/leaderboard"

echo
if command -v mpirun >/dev/null 2>&1 && [ -f "$RESULTS/perception/vision_cache.h5" ]; then
  echo "== MPI: the same sweep across ranks, and the cost of a block (bench/mpi_bench.sh)"
  HAZSIM_BUILD_DIR="$BUILD" bench/mpi_bench.sh
  echo "== MPI: rank 0's work per block (decode a block's totals, hand it off) for blocks of 10 and 1000 runs, and a"
  echo "   rank's (totals and message, its shard written) (Google Benchmark)"
  "$BUILD/bench/hazsim_bench" --benchmark_filter='BM_Rank|BM_SimulateBlock' --benchmark_min_time=1
  echo
fi

echo "== A planner written in Python against the same planner in C++ (bench/python_planner_bench.py)"
PYTHONPATH="$BUILD/python" /usr/bin/python3 bench/python_planner_bench.py

echo "== hazsim.VectorEnv(n) against n hazsim.Env: steps per CPU second (bench/python_vector_env_bench.py)"
PYTHONPATH="$BUILD/python" /usr/bin/python3 bench/python_vector_env_bench.py

echo "== Language perception on the real data: Table II, the 9-fold likelihood, the cache build, and one"
echo "   SVM-rbf fit per libsvm kernel cache size (MB); one run each, wall seconds, $(nproc) cores"
# Each part's output is shown as it comes and kept for the comparison (a `tee /dev/stderr` would
# reopen, and so truncate, a log file that stderr is redirected to).
shown=$(mktemp)
trap 'rm -f "$shown"' EXIT
"$BUILD/bench/hazsim_bench" --benchmark_filter='BM_Language|BM_SvmRbf' | tee "$shown"
hazsim_output=$(cat "$shown")
hazsim_table=$(awk '/^BM_LanguageTable\/0/ { print $2 }' <<<"$hazsim_output")
libsvm_table=$(awk '/^BM_LanguageTable\/1/ { print $2 }' <<<"$hazsim_output")
awk -v a="$hazsim_table" -v b="$libsvm_table" 'BEGIN { if (a > 0 && b > 0)
  printf "Table II on %d cores: %.1f s with SVM-linear by liblinear (the default; target: <= 40 s), %.1f s by libsvm (%.1f times as long)\n", '"$(nproc)"', a, b, b / a }'
hazsim_folds=$(awk '/^BM_LanguageLikelihood9Fold/ { print $2 }' <<<"$hazsim_output")

[ "${HAZSIM_BENCH_SKLEARN:-1}" = 0 ] && exit 0
echo "== scikit-learn 1.2 on the same features, for comparison (hazsim does not use it)"
if ! /usr/bin/python3 -c 'import sklearn' 2>/dev/null; then
  echo "installing Debian's python3-sklearn for this comparison"
  if [ "$(id -u)" = 0 ]; then apt-get install -y -q --no-install-recommends python3-sklearn >/dev/null
  else sudo -n apt-get install -y -q --no-install-recommends python3-sklearn >/dev/null; fi
fi
folds=()
[ -n "${HAZSIM_BENCH_SKLEARN_FOLDS:-}" ] && folds=(--folds "$HAZSIM_BENCH_SKLEARN_FOLDS")
/usr/bin/python3 bench/sklearn_language.py "$CACHE/dataset.h5" "$CACHE/glove.6B.100d.h5" "${folds[@]}" | tee "$shown"
sklearn_output=$(cat "$shown")
sklearn_table=$(awk '/^sklearn table/ { print $(NF - 1) }' <<<"$sklearn_output")
sklearn_folds=$(awk '/-fold SVM-rbf likelihood/ { print $5 }' <<<"$sklearn_output")
awk -v h="$hazsim_table" -v s="$sklearn_table" \
  'BEGIN { printf "Table II: hazsim %.1f s, scikit-learn %.1f s: scikit-learn takes %.1f times as long\n", h, s, s / h }'
if [ -n "$sklearn_folds" ]; then
  awk -v h="$hazsim_folds" -v s="$sklearn_folds" \
    'BEGIN { printf "9-fold likelihood: hazsim %.1f s, scikit-learn %.1f s: %.1f times as long\n", h, s, s / h }'
fi
