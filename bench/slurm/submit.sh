#!/usr/bin/env bash
# Submits a sharded `jig bench` to Slurm: a job array of N shards, then a merge
# job that starts once every shard has ended (--dependency=afterany: a shard
# that exits 1 for an invalid plan still wrote its records, and the merge
# reports it; a shard that wrote nothing makes the merge fail with
# "shard K/N missing"). Prints the array's and the merge's job ids.
#
#   bench/slurm/submit.sh [-n N] [-o OUTDIR] [-c CPUS] [-j JIG] [-p PARTITION] [-t TIME] [-- BENCH ARGS...]
#
#   -n N       shards (array tasks 1..N; shard K of N is instances i with i mod N == K-1)   default 4
#   -o OUTDIR  shared folder for shard-K.jsonl, the logs, merged.json, plots/, table.txt  default bench-slurm-out
#   -c CPUS    CPUs per shard (its `--jobs`)                                             default 1
#   -j JIG     the jig executable, as every node sees it                                 default: jig on PATH
#   -p, -t     sbatch --partition and --time (unset: the cluster's defaults)
#   BENCH ARGS datasets and flags of `jig bench` (default: the regression set)
# Example: bench/slurm/submit.sh -n 16 -c 4 -o /scratch/run1 -- datasets/mpeg7-pairs --time-limit 60
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
n=4 out=bench-slurm-out cpus=1 jig=$(command -v jig || true) extra=()
while getopts "n:o:c:j:p:t:" opt; do
  case $opt in
    n) n=$OPTARG ;;
    o) out=$OPTARG ;;
    c) cpus=$OPTARG ;;
    j) jig=$OPTARG ;;
    p) extra+=(--partition "$OPTARG") ;;
    t) extra+=(--time "$OPTARG") ;;
    *) sed -n '2,17p' "$0" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ "${1:-}" = "--" ] && shift
if ! [[ $n =~ ^[1-9][0-9]*$ ]]; then echo "submit.sh: -n: '$n' is not a positive number of shards" >&2; exit 2; fi
if ! [[ $cpus =~ ^[1-9][0-9]*$ ]]; then echo "submit.sh: -c: '$cpus' is not a positive number of CPUs" >&2; exit 2; fi
if [ -z "$jig" ] || [ ! -x "$jig" ]; then echo "submit.sh: -j: '${jig:-jig}': no jig executable (give -j PATH)" >&2; exit 2; fi
jig=$(cd "$(dirname "$jig")" && pwd)/$(basename "$jig")
mkdir -p "$out"
out=$(cd "$out" && pwd)
rm -f "$out"/shard-*.jsonl "$out"/merged.json
# The jobs' settings reach them through sbatch's default --export=ALL (a variable
# list, --export=ALL,X=Y, makes slurmd load root's login environment: seconds per job).
export JIG="$jig" JIG_SHARDS="$n" JIG_OUT="$out" JIG_JOBS="$cpus"
array=$(sbatch --parsable "${extra[@]}" --job-name=jig-bench --array=1-"$n" --cpus-per-task="$cpus" \
  --output="$out/shard-%a.log" "$here/shard.sbatch" "$@")
array=${array%%;*}
merge=$(sbatch --parsable "${extra[@]}" --job-name=jig-bench-merge --dependency=afterany:"$array" \
  --output="$out/merge.log" "$here/merge.sbatch")
merge=${merge%%;*}
echo "array $array merge $merge"
