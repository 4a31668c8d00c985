#!/bin/bash
# A sweep across the nodes of a Slurm cluster: one MPI rank per node, one OpenMP thread per core
# inside it (docs/mpi.md). Submit with `sbatch examples/slurm/sweep.sbatch`; the output directory
# and the scenario are set below or by the environment (sbatch --export=SCENARIO=…,OUT=…).
#
# If the job is stopped (time limit, scancel, a node lost), the finished blocks are in
# $OUT/sweep.journal: submit the same script with RESUME=1 to continue it, with any number of
# nodes. The results are the same bytes as an unbroken sweep on one machine.
#
#SBATCH --job-name=hazsim-sweep
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=02:00:00
#SBATCH --signal=TERM@120
# `--signal=TERM@120`: two minutes before the time limit every rank gets SIGTERM, and the job stops
# between blocks with every finished block saved (rather than being killed in the middle of one).

set -euo pipefail

HAZSIM=${HAZSIM:-build/hazsim}         # the same build on every node (a shared file system)
SCENARIO=${SCENARIO:-scenarios/iros22.toml}
OUT=${OUT:-results/iros22-cluster}     # on the shared file system: every rank writes its blocks there
RUNS=${RUNS:-}                         # e.g. RUNS=1000000 to override the scenario's runs
BLOCK_RUNS=${BLOCK_RUNS:-}             # a few blocks per rank balance the load (docs/mpi.md)
RESUME=${RESUME:-0}

# Every rank reads the data and the perception caches itself: set HAZSIM_DATA / HAZSIM_CACHE to
# paths every node sees if they are not the defaults.
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
export OMP_PROC_BIND=close OMP_PLACES=cores

arguments=(sweep "$SCENARIO" --out "$OUT" --quiet)
[ -n "$RUNS" ] && arguments+=(--runs "$RUNS")
[ -n "$BLOCK_RUNS" ] && arguments+=(--block-runs "$BLOCK_RUNS")
[ "$RESUME" = 1 ] && arguments+=(--resume)

# --kill-on-bad-exit: a rank that dies ends the job at once (its blocks are simply not saved).
srun --kill-on-bad-exit=1 --mpi=pmix "$HAZSIM" "${arguments[@]}"
# Without Slurm's PMIx plug-in, OpenMPI's own launcher does the same:
#   (then ask for `#SBATCH --signal=B:USR1@120` instead, start mpirun in the background and pass the
#   signal on: `trap 'kill -USR1 $pid' USR1; mpirun … & pid=$!; wait $pid; wait $pid`: mpirun hands
#   SIGUSR1 to every rank and lets the job end by itself, docs/mpi.md "Graceful stop")
#   mpirun -np "$SLURM_NTASKS" --map-by ppr:1:node:pe="$SLURM_CPUS_PER_TASK" "$HAZSIM" "${arguments[@]}"
#
# The resume line, after a stop (the journal knows its block size; the number of nodes may differ):
#   RESUME=1 sbatch --nodes=8 examples/slurm/sweep.sbatch
