#!/usr/bin/env bash
# One array task of bench/slurm/submit.sh: shard SLURM_ARRAY_TASK_ID of JIG_SHARDS.
# Arguments: the datasets and flags of `jig bench`. Environment: JIG, JIG_SHARDS, JIG_OUT, JIG_JOBS.
#SBATCH --job-name=jig-bench
set -euo pipefail
k=${SLURM_ARRAY_TASK_ID:?run by sbatch --array}
exec "$JIG" bench "$@" --jobs "${JIG_JOBS:-1}" --shard "$k/$JIG_SHARDS" --json "$JIG_OUT/shard-$k.jsonl"
