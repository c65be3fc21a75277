#!/usr/bin/env bash
# The merge job of bench/slurm/submit.sh: every shard-K.jsonl (K = 1..JIG_SHARDS) into merged.json,
# plots/ and table.txt (the table of one run). Environment: JIG, JIG_SHARDS, JIG_OUT.
#SBATCH --job-name=jig-bench-merge
set -euo pipefail
files=()
for k in $(seq 1 "$JIG_SHARDS"); do files+=("$JIG_OUT/shard-$k.jsonl"); done
"$JIG" bench merge "${files[@]}" --json "$JIG_OUT/merged.json" --plots "$JIG_OUT/plots" 2> >(tee "$JIG_OUT/table.txt" >&2)
