#!/usr/bin/env bash
# One uwbsim command split over a Slurm job array: array task K of N runs
#   $UWBSIM COMMAND ARGS... --out OUT/part-K --shard K/N
# and `uwbsim merge OUT/part-1 ... OUT/part-N --out DIR` afterwards gives what one unsharded run writes.
# Works for every command that takes --shard K/N and --out (dataset today).
#
# Usage:
#   UWBSIM=/path/to/uwbsim sbatch --array=1-N [sbatch options] scripts/slurm/uwbsim-shards.sbatch \
#       OUT COMMAND [ARGS...]
# UWBSIM defaults to `uwbsim` on PATH; like the rest of the submitter's environment, sbatch passes it to
# the tasks (its default --export=ALL). OUT must be on a file system every node sees. K counts from the
# array's first index, so --array=0-2 works too, but the indices must be consecutive (no step, no list).
# Example (README.md, "Running shards"):
#   sbatch --wait --array=1-8 scripts/slurm/uwbsim-shards.sbatch data/parts dataset --recipe scenes/recipes/training.yaml
#   uwbsim merge data/parts/part-{1..8} --out data/training
#SBATCH --job-name=uwbsim-shards
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail

if [[ -z "${SLURM_ARRAY_TASK_ID:-}" || -z "${SLURM_ARRAY_TASK_COUNT:-}" || -z "${SLURM_ARRAY_TASK_MIN:-}" ]]; then
  echo "uwbsim-shards: not a job array task: submit with sbatch --array=1-N" >&2
  exit 2
fi
if (($# < 2)); then
  echo "uwbsim-shards: usage: sbatch --array=1-N uwbsim-shards.sbatch OUT COMMAND [ARGS...]" >&2
  exit 2
fi
out="$1"
shift
count="$SLURM_ARRAY_TASK_COUNT"
index=$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN + 1))
if ((index < 1 || index > count)) || [[ "${SLURM_ARRAY_TASK_STEP:-1}" != 1 ]]; then
  echo "uwbsim-shards: array task ${SLURM_ARRAY_TASK_ID} of ${count} (min ${SLURM_ARRAY_TASK_MIN}," \
       "step ${SLURM_ARRAY_TASK_STEP:-1}): the array indices must be consecutive, e.g. --array=1-N" >&2
  exit 2
fi
uwbsim="${UWBSIM:-uwbsim}"
mkdir -p "$out"
echo "uwbsim-shards: shard ${index}/${count} on $(hostname -s): $uwbsim $* --out $out/part-$index --shard ${index}/${count}"
exec "$uwbsim" "$@" --out "$out/part-$index" --shard "${index}/${count}"
