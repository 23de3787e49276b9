#!/bin/bash
# navbench evaluation across a Slurm allocation: one MPI rank per task, the
# episodes dealt round-robin, rank 0 merging into one run directory on the
# shared filesystem. Resubmitting the same script resumes (any task count).
#
#   sbatch --export=ALL,AGENT=feudalnav,DATA=/shared/navbench/data scripts/slurm/eval.sbatch
#
#SBATCH --job-name=navbench-eval
#SBATCH --ntasks=8
#SBATCH --cpus-per-task=2
#SBATCH --time=04:00:00
#SBATCH --output=navbench-eval-%j.log
set -euo pipefail

AGENT=${AGENT:-feudalnav}
DATA=${DATA:?set DATA to a directory with episodes/<set>/ and scenes/ (navbench bench eval --data or reproduce writes one)}
EPISODES=${EPISODES:-$(ls -d "$DATA"/episodes/*/ | head -n 1)}
OUT=${OUT:-runs/$AGENT-$SLURM_JOB_NAME}
NAVBENCH=${NAVBENCH:-build/apps/navbench}

# Headless rendering needs no display; each task renders with its own EGL context.
srun --mpi=pmix "$NAVBENCH" eval --mpi --agent "$AGENT" --episodes "$EPISODES" --scenes "$DATA/scenes" \
    --threads "$SLURM_CPUS_PER_TASK" --batch 4 --progress log --out "$OUT" --resume
