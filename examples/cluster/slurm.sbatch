#!/bin/bash
# One Slurm array task per share of the frame list: task K of N renders
# share K/N (task IDs from 1), on the CPUs the task was given. The shares
# are disjoint and together the whole list; --resume makes a task that is
# run again (requeued, or the array resubmitted) skip the frames already
# written.
#
#     sbatch slurm.sbatch frames.json
#     sbatch --array=1-64 slurm.sbatch jobs.json
#
#SBATCH --job-name=scanlit
#SBATCH --array=1-16
#SBATCH --cpus-per-task=4
#SBATCH --output=scanlit-%A_%a.log
set -euo pipefail
: "${SLURM_ARRAY_TASK_ID:?run this with sbatch, as an array job}"
exec "${SCANLIT:-scanlit}" -q --resume -j "${SLURM_CPUS_PER_TASK:-1}" \
    --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" "$@"
