#!/usr/bin/env bash
# Example Slurm batch script for a drnsim parameter sweep (docs/scale-out.md, "Slurm").
#
#   sbatch tools/slurm-sweep.sh SWEEP.yaml OUT_DIR [more drnsim sweep options]
#
# One MPI rank per task, one worker thread per rank (the default under an MPI launcher): ask
# Slurm for as many tasks as cores you want to use. OUT_DIR must be on a filesystem every node
# sees at the same path (the sweep's unit records are written there by every rank and read by
# rank 0 at the end). Adjust the #SBATCH lines to your cluster; `--resume` is always passed, so
# resubmitting the same script after a timeout, a preemption or a dead node continues the
# sweep where it stopped (finished units are never rerun).
#SBATCH --job-name=drnsim-sweep
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=32
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --output=drnsim-sweep-%j.log
#SBATCH --requeue
set -euo pipefail

if (($# < 2)); then
  echo "usage: sbatch $0 SWEEP.yaml OUT_DIR [drnsim sweep options]" >&2
  exit 2
fi
sweep=$1
out=$2
shift 2

# The drnsim to run: $DRNSIM, else the release build of the submitting checkout.
drnsim=${DRNSIM:-${SLURM_SUBMIT_DIR:-$PWD}/build/release/drnsim}
cd "${SLURM_SUBMIT_DIR:-$PWD}"

# Debian's OpenMPI reads the allocation from Slurm (nodes and tasks): no hostfile needed.
# Under `srun` instead (a Slurm built with PMIx): srun --mpi=pmix "$drnsim" sweep ...
# mpirun refuses to run as root unless told; harmless for other users.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# --bind-to core: each rank keeps its core (its caches) for the whole sweep.
exec mpirun --bind-to core "$drnsim" sweep "$sweep" --out "$out" --resume --threads 1 "$@"
