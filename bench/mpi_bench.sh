#!/usr/bin/env bash
# `make bench`, the MPI part (docs/mpi.md, "Measured"): the paper's sweep (scenarios/iros22.toml,
# 64 cells × 1000 runs) on one process and across 1, 2 and 3 MPI ranks, and the cost of one block
# — the slope of the sweep's time over its number of blocks, on one process and across 2 ranks —
# and rank 0's CPU per block against the block's record volume (records "all", 3 ranks).
# On a 2-core machine, 3 ranks (and 2 ranks × 2 threads) oversubscribe the cores: those rows
# measure the overhead of sharing, not a speed-up. Times are the sweep's own ("simulated … in X s":
# from the first block out to the last one handed off), medians of 5; nothing is asserted.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD="${HAZSIM_BUILD_DIR:-$ROOT/build}"
cd "$ROOT"
MPIRUN=(mpirun --oversubscribe --allow-run-as-root)
SCENARIO=scenarios/iros22.toml
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT

# sweep_seconds RANKS THREADS [OPTIONS…]: the median sweep time of 5 (RANKS 0: no mpirun at all).
sweep_seconds() {
  local ranks=$1 threads=$2
  shift 2
  for run in 1 2 3 4 5; do
    rm -rf "$OUT/sweep"
    if [ "$ranks" = 0 ]; then
      OMP_NUM_THREADS=$threads "$BUILD/hazsim" sweep "$SCENARIO" --out "$OUT/sweep" --quiet "$@"
    else
      OMP_NUM_THREADS=$threads "${MPIRUN[@]}" -np "$ranks" "$BUILD/hazsim" sweep "$SCENARIO" --out "$OUT/sweep" --quiet "$@"
    fi | grep -oP '^simulated .* in \K[0-9.]+'
  done | sort -g | sed -n 3p
}

echo "== $SCENARIO across MPI ranks on $(nproc) cores (median sweep time of 5; 20 blocks of 50 runs)"
reference=$(sweep_seconds 0 2)
printf '   %-36s %7.3f s\n' "one process, 2 threads" "$reference"
single=$(sweep_seconds 0 1)
printf '   %-36s %7.3f s\n' "one process, 1 thread" "$single"
for ranks in 1 2 3; do
  seconds=$(sweep_seconds "$ranks" 1)
  note=""
  [ "$ranks" -gt "$(nproc)" ] && note="  (oversubscribed: $ranks ranks on $(nproc) cores)"
  printf '   %-36s %7.3f s   %.2f× one process on 2 threads%s\n' "mpirun -np $ranks, 1 thread per rank" "$seconds" \
    "$(awk -v a="$reference" -v b="$seconds" 'BEGIN { print a / b }')" "$note"
done
seconds=$(sweep_seconds 2 2)
printf '   %-36s %7.3f s   %.2f× one process on 2 threads  (oversubscribed: 4 threads on %s cores)\n' \
  "mpirun -np 2, 2 threads per rank" "$seconds" "$(awk -v a="$reference" -v b="$seconds" 'BEGIN { print a / b }')" "$(nproc)"

echo
echo "== The cost of a block: the same 1000 runs in 5 … 500 blocks (least-squares slope of time over blocks;"
echo "   not 1 block, which 2 ranks of 1 thread cannot share while one process's 2 threads do)"
# Both ways at each block count in turn, so that the machine's drift falls on both alike.
single_points="" mpi_points=""
for block_runs in 200 50 10 2; do
  blocks=$((1000 / block_runs))
  single=$(sweep_seconds 0 2 --block-runs "$block_runs")
  across=$(sweep_seconds 2 1 --block-runs "$block_runs")
  single_points+="$blocks $single"$'\n'
  mpi_points+="$blocks $across"$'\n'
  printf '   %4d blocks: one process, 2 threads %7.3f s   mpirun -np 2, 1 thread per rank %7.3f s\n' "$blocks" "$single" "$across"
done
slope() { awk '$1 <= 100 { n++; sx += $1; sy += $2; sxx += $1 * $1; sxy += $1 * $2 } END { print 1000 * (n * sxy - sx * sy) / (n * sxx - sx * sx) }'; }
single_slope=$(printf '%s' "$single_points" | slope)
mpi_slope=$(printf '%s' "$mpi_points" | slope)
printf '   per block, 5 to 100 blocks (10 to 200 runs each): one process %.2f ms, across 2 ranks %.2f ms: %.2f ms more\n' \
  "$single_slope" "$mpi_slope" "$(awk -v a="$single_slope" -v b="$mpi_slope" 'BEGIN { print b - a }')"
echo "   (one process's block: handed off, journalled with an fsync; across ranks also: sent, received, decoded)"
awk -v single="$(printf '%s' "$single_points" | awk '$1 == 500 { print $2 }')" \
    -v across="$(printf '%s' "$mpi_points" | awk '$1 == 500 { print $2 }')" \
  'BEGIN { printf "   at 500 blocks of 2 runs the journal sets the pace: %.2f ms per block on one process, %.2f ms across 2 ranks\n",
           1000 * single / 500, 1000 * across / 500 }'

echo
echo "== Rank 0's CPU per block against the records in it: records \"all\", 40 blocks of 10 to 1000 runs × 64 cells,"
echo "   3 ranks of 1 thread (oversubscribed); rank 0's own line (answering messages, totals, journal; not its"
echo "   polling nor its share of the simulation), median of 5"
# rank_zero_us BLOCK_RUNS: the median µs per block rank 0 reports over 40 blocks of BLOCK_RUNS runs (the
# same number of blocks each time, so that the job's fixed costs weigh the same on each figure).
rank_zero_us() {
  for run in 1 2 3 4 5; do
    rm -rf "$OUT/sweep"
    OMP_NUM_THREADS=1 "${MPIRUN[@]}" -np 3 "$BUILD/hazsim" sweep "$SCENARIO" --out "$OUT/sweep" --runs $((40 * $1)) \
      --records all --block-runs "$1" --quiet | grep -oP '^rank 0 coordinated .*\(\K[0-9.]+(?= µs per block)'
  done | sort -g | sed -n 3p
}
for block_runs in 10 50 250 1000; do
  printf '   blocks of %4d runs (%6d records): %6s µs of rank 0 CPU per block\n' "$block_runs" "$((block_runs * 64))" \
    "$(rank_zero_us "$block_runs")"
done
