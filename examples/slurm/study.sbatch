#!/bin/bash
# A study (a scenario family, or a leaderboard file) across the nodes of a Slurm cluster: the
# members are swept one after the other, each member's blocks spread over every rank
# (docs/mpi.md). Submit with `sbatch examples/slurm/study.sbatch`.
#
# A study continues where it stopped: the same command reuses the finished sweeps and resumes the
# interrupted one from its journal, with any number of nodes. So the resume line is the same
# script, submitted again.
#
#SBATCH --job-name=hazsim-study
#SBATCH --nodes=8
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=12:00:00
#SBATCH --signal=TERM@120
# `--signal=TERM@120`: two minutes before the time limit every rank gets SIGTERM, and the study
# stops between blocks with every finished block saved.

set -euo pipefail

HAZSIM=${HAZSIM:-build/hazsim}          # the same build on every node (a shared file system)
FAMILY=${FAMILY:-scenarios/families/school-segments.toml}
OUT=${OUT:-results/study-cluster}       # on the shared file system: every rank writes its blocks there and reads its scenarios/

export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
export OMP_PROC_BIND=close OMP_PLACES=cores

srun --kill-on-bad-exit=1 --mpi=pmix "$HAZSIM" study "$FAMILY" --out "$OUT" --quiet
# Without Slurm's PMIx plug-in:
#   (then ask for `#SBATCH --signal=B:USR1@120` instead, start mpirun in the background and pass the
#   signal on: `trap 'kill -USR1 $pid' USR1; mpirun … & pid=$!; wait $pid; wait $pid`: mpirun hands
#   SIGUSR1 to every rank and lets the job end by itself, docs/mpi.md "Graceful stop")
#   mpirun -np "$SLURM_NTASKS" --map-by ppr:1:node:pe="$SLURM_CPUS_PER_TASK" "$HAZSIM" study "$FAMILY" --out "$OUT" --quiet
#
# The resume line, after a stop (any number of nodes):
#   sbatch --nodes=4 examples/slurm/study.sbatch
# and to discard an earlier run of the study and start afresh, add --restart to the hazsim line.
