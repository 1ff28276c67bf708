#!/usr/bin/env bash
# A benchmark study across the machines of a Slurm cluster: a job array of `rtb bench`
# shards, one per array task on whatever nodes the cluster gives, then a merge job (after
# every shard has succeeded) that writes one CSV with each row's node and CPU and one
# machine.json per node (bench/slurm/merge.py). docs/benchmarks.md, "A study on a Slurm
# cluster".
#
#   bench/slurm/study.sh --shards N --out DIR [--rtb PATH] [--wait] [--sbatch "OPTIONS"]
#                        [-- RTB BENCH OPTIONS]
#
#   --shards N    the array's size: the sweep cut into N slices (rtb bench --shard i/N)
#   --out DIR     the study: DIR/shards/<i>/, DIR/logs/, then DIR/bench.csv, DIR/machines/
#   --rtb PATH    the program every node runs (default: build/release/tools/rtb), on a
#                 file system the nodes share, as DIR must be
#   --wait        return when the merge has run, with its exit status
#   --sbatch "…"  more sbatch options for both jobs (a partition, an account, a time limit)
#   after --       options for rtb bench (default: --full)
# Prints the two job ids.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
shards="" out="" rtb="$root/build/release/tools/rtb" wait=() extra="" bench=(--full)
# Bad usage: one line, exit 2.
usage() {
  echo "study.sh: $1 (usage: study.sh --shards N --out DIR [--rtb PATH] [--wait] [--sbatch OPTIONS] [-- RTB BENCH OPTIONS])" >&2
  exit 2
}
while (($#)); do
  case "$1" in
  --shards) shards=${2:-}; shift 2 || usage "--shards needs a number" ;;
  --out) out=${2:-}; shift 2 || usage "--out needs a directory" ;;
  --rtb) rtb=${2:-}; shift 2 || usage "--rtb needs a path" ;;
  --wait) wait=(--wait); shift ;;
  --sbatch) extra=${2:-}; shift 2 || usage "--sbatch needs options" ;;
  --) shift; bench=("$@"); break ;;
  *) usage "unknown option $1" ;;
  esac
done
[[ $shards =~ ^[1-9][0-9]*$ ]] || usage "--shards: expected a whole number >= 1 (got '${shards}')"
((shards <= 4096)) || usage "--shards: at most 4096 (rtb bench --shard)"
[ -n "$out" ] || usage "--out: the study's directory is needed"
[ -x "$rtb" ] || usage "--rtb: $rtb is not an executable program"
command -v sbatch >/dev/null || { echo "study.sh: sbatch not found: run this on a Slurm cluster's login node" >&2; exit 2; }
if [ -e "$out/bench.csv" ] || [ -d "$out/shards" ]; then
  echo "study.sh: $out already holds a study; give a new --out" >&2
  exit 2
fi
mkdir -p "$out/logs"
out=$(cd "$out" && pwd)
rtb=$(cd "$(dirname "$rtb")" && pwd)/$(basename "$rtb")

# shellcheck disable=SC2086 # the extra sbatch options, split as words
array=$(RTB="$rtb" STUDY="$out" RTB_BENCH_ARGS="${bench[*]}" \
  sbatch --parsable --export=ALL --array="0-$((shards - 1))" \
    --output="$out/logs/shard_%a.out" $extra "$here/shard.sbatch")
array=${array%%;*}
status=0
# shellcheck disable=SC2086
merge=$(sbatch --parsable --job-name=rtb-bench-merge --dependency="afterok:$array" \
  --kill-on-invalid-dep=yes --output="$out/logs/merge.out" $extra "${wait[@]}" \
  --wrap "/usr/bin/python3 '$here/merge.py' '$out' --shards $shards") || status=$?
merge=${merge%%;*}
echo "study.sh: shards: job $array (array 0-$((shards - 1))); merge: job $merge -> $out/bench.csv"
if ((status != 0)); then
  echo "study.sh: the merge did not succeed (exit $status): see $out/logs/" >&2
fi
exit "$status"
