#!/bin/bash
# Submits a sharded modelseg run to SLURM: a job array (one task per shard) and a merge job
# that depends on the whole array (afterok). Prints the job ids.
#
#   scripts/slurm/submit.sh --shards N --out DIR [--cpus C] [--partition P] [--bin PATH]
#                           [--dry-run] -- sweep --config BASE.json --grid GRID.json
#   scripts/slurm/submit.sh --shards 8 --out /shared/runs/k -- bench --config benchmarks/paper.json
#
# DIR must be on a file system every node sees. The result is DIR/merged; shard K writes
# DIR/shard-K and its log slurm-<job>_<K>.out in DIR/logs. --dry-run prints the sbatch
# commands instead of running them (the default test suite checks them).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
shards="" out="" cpus=1 partition="" bin="$repo/build/modelseg" dry=0
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --cpus) cpus=$2; shift 2 ;;
    --partition) partition=$2; shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    --dry-run) dry=1; shift ;;
    --) shift; break ;;
    *) echo "submit.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[ $# -gt 0 ] || { echo "submit.sh: give the modelseg command after --, e.g. -- sweep --config C --grid G" >&2; exit 2; }
case "$1" in bench|sweep) ;; *) echo "submit.sh: the command must be bench or sweep, not $1" >&2; exit 2 ;; esac
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: --shards must be a positive whole number" >&2; exit 2; }
[ -n "$out" ] || { echo "submit.sh: --out DIR is required" >&2; exit 2; }
for a in "$@"; do
  case "$a" in --out|--shard|--out=*|--shard=*) echo "submit.sh: $a is set by submit.sh" >&2; exit 2 ;; esac
  case "$a" in *[[:space:]]*) echo "submit.sh: arguments with spaces are not supported: '$a'" >&2; exit 2 ;; esac
done
out=$(realpath -m "$out")
args="$*"
part=()
[ -n "$partition" ] && part=(--partition "$partition")
export_vars="ALL,MODELSEG_BIN=$bin,MODELSEG_OUT=$out,MODELSEG_SHARDS=$shards,MODELSEG_ARGS=$args"
array_cmd=(sbatch --parsable --array="1-$shards" --cpus-per-task="$cpus" "${part[@]}"
           --chdir="$repo" --output="$out/logs/slurm-%A_%a.out" --export="$export_vars"
           "$here/shard.sbatch")
merge_cmd=(sbatch --parsable --dependency=afterok:ARRAY_JOB_ID --cpus-per-task=1 "${part[@]}"
           --chdir="$repo" --output="$out/logs/slurm-%j.out" --export="$export_vars"
           "$here/merge.sbatch")
if [ "$dry" = 1 ]; then
  echo "${array_cmd[*]}"
  echo "${merge_cmd[*]}"
  exit 0
fi
mkdir -p "$out/logs"
array_id=$("${array_cmd[@]}")
array_id=${array_id%%;*}
merge_cmd=("${merge_cmd[@]/ARRAY_JOB_ID/$array_id}")
merge_id=$("${merge_cmd[@]}")
merge_id=${merge_id%%;*}
echo "array job $array_id ($shards shards), merge job $merge_id -> $out/merged"
echo "$array_id $merge_id" > "$out/jobs"
