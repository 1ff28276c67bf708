#!/bin/bash
# One shard of an rtb bench study: array task i of n runs `rtb bench --shard i/n` on the
# node Slurm gives it, alone there (--exclusive: a benchmark shares no node). Submitted by
# bench/slurm/study.sh, which sets RTB (the program), STUDY (the study's directory) and
# RTB_BENCH_ARGS (the sweep's options). docs/benchmarks.md, "A study on a Slurm cluster".
#SBATCH --job-name=rtb-bench
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --exclusive
set -euo pipefail
: "${RTB:?RTB: the rtb program}" "${STUDY:?STUDY: the study directory}"
i=$SLURM_ARRAY_TASK_ID
n=$SLURM_ARRAY_TASK_COUNT
dir="$STUDY/shards/$i"
mkdir -p "$dir"
# shellcheck disable=SC2086 # the sweep's options, split as words
"$RTB" bench --shard "$i/$n" --out "$dir" --no-progress ${RTB_BENCH_ARGS:-}
# The node, as the cluster names it, for the merge (written last: a shard with it is whole).
printf '%s\n' "${SLURMD_NODENAME:-$(hostname -s)}" > "$dir/node"
