#!/bin/bash
# navbench evaluation across a Slurm allocation: one MPI rank per task, the
# episodes dealt round-robin, rank 0 merging into one run directory on the
# shared filesystem. Resubmitting the same script resumes (any task count).
#
#   sbatch --export=ALL,AGENT=feudalnav,DATA=/shared/navbench/data scripts/slurm/eval.sbatch
#   sbatch --export=ALL,AGENT=feudalnav,DATA=/shared/navbench/data,PRESET=paper scripts/slurm/eval.sbatch
# With PRESET (quick|medium|paper) the episodes are generated first over
# DATA/scenes, the homes shared by the tasks (episodes generate --mpi).
#
#SBATCH --job-name=navbench-eval
#SBATCH --ntasks=8
#SBATCH --cpus-per-task=2
#SBATCH --time=04:00:00
#SBATCH --output=navbench-eval-%j.log
set -euo pipefail

AGENT=${AGENT:-feudalnav}
DATA=${DATA:?set DATA to a directory with episodes/<set>/ and scenes/ (navbench bench eval --data or reproduce writes one)}
OUT=${OUT:-runs/$AGENT-$SLURM_JOB_NAME}
NAVBENCH=${NAVBENCH:-build/apps/navbench}

if [ -n "${PRESET:-}" ]; then
  EPISODES=${EPISODES:-$DATA/episodes/$PRESET-s${SEED:-0}-slurm}
  # generation.json is written last: its presence means a complete dataset.
  [ -f "$EPISODES/generation.json" ] || srun --mpi=pmix "$NAVBENCH" episodes generate --mpi --scenes "$DATA/scenes" \
      --preset "$PRESET" --seed "${SEED:-0}" --threads "$SLURM_CPUS_PER_TASK" --out "$EPISODES"
fi
EPISODES=${EPISODES:-$(ls -d "$DATA"/episodes/*/ | head -n 1)}

# Headless rendering needs no display; each task renders with its own EGL context.
srun --mpi=pmix "$NAVBENCH" eval --mpi --agent "$AGENT" --episodes "$EPISODES" --scenes "$DATA/scenes" \
    --threads "$SLURM_CPUS_PER_TASK" --batch 4 --progress log --out "$OUT" --resume
