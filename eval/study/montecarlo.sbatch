#!/bin/bash
# A trisense Monte Carlo study as a Slurm array job: array task I of N runs
# shard I/N of the study (trisense reads SLURM_ARRAY_TASK_ID, _COUNT and
# _MIN) into its own folder on a file system every node sees.
#
#   sbatch --array=0-7 --export=ALL,STUDY=/scratch/study,TRIALS=100 montecarlo.sbatch
#   trisense merge /scratch/study/shard_* --out /scratch/study/all
#
# STUDY (folder) and TRIALS (per cell) are required; SCENARIO (a scenario
# file; default: the built-in paper_bridge), SEED (default 1), STUDY_ARGS
# (more montecarlo options: --set, --sweep, --vary) and TRISENSE (the
# executable; default: trisense on the PATH) are optional. A task that is
# requeued or resubmitted resumes its shard.
#SBATCH --job-name=trisense-montecarlo
#SBATCH --cpus-per-task=2
#SBATCH --output=trisense-montecarlo-%A_%a.out
set -euo pipefail
: "${STUDY:?set STUDY, the study folder}" "${TRIALS:?set TRIALS, the trials per cell}"
# shellcheck disable=SC2086 # SCENARIO and STUDY_ARGS are word lists
exec "${TRISENSE:-trisense}" montecarlo ${SCENARIO:-} --trials "$TRIALS" --seed "${SEED:-1}" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" ${STUDY_ARGS:-} --out "$STUDY/shard_$SLURM_ARRAY_TASK_ID"
