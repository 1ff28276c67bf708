#!/usr/bin/env bash
# A study across a Slurm cluster, end to end on a real one: a private single-node Slurm
# (munged, slurmctld, slurmd from Debian; bench/slurm/local_cluster.sh) is configured in a
# scratch directory, started, given the study (bench/slurm/study.sh: a job array of three
# rtb bench shards, then the merge job), and stopped. The merged CSV must be the rows of the
# shards, each with its node and CPU; a partial study must not merge; plot.py must group a
# CSV of two machines by machine.
#   slurm_study_test.sh RTB SOURCE_DIR
set -euo pipefail
rtb=$1 src=$2
work=$(mktemp -d)
cluster=$work/cluster
cleanup() {
  "$src/bench/slurm/local_cluster.sh" stop "$cluster" || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

eval "$("$src/bench/slurm/local_cluster.sh" start "$cluster")"
[ -n "${SLURM_CONF:-}" ] || fail "local_cluster.sh start printed no SLURM_CONF"
study=$work/study
"$src/bench/slurm/study.sh" --shards 3 --out "$study" --rtb "$rtb" --wait -- \
  --quick --frames 1 --warmup 0 --max-triangles 2000 || {
  cat "$study"/logs/* >&2 || true
  fail "study.sh --wait did not succeed"
}
node=$(hostname -s)

/usr/bin/python3 - "$study" "$node" <<'PY'
import csv, json, os, sys
study, node = sys.argv[1], sys.argv[2]
with open(os.path.join(study, "bench.csv"), newline="") as f:
    merged = f.read().splitlines()
shard_header, shard_rows = None, []
for i in range(3):
    d = os.path.join(study, "shards", str(i))
    with open(os.path.join(d, f"bench_{i}of3.csv")) as f:
        lines = f.read().splitlines()
    assert shard_header in (None, lines[0]), f"shard {i}: another header"
    shard_header = lines[0]
    assert len(lines) > 1, f"shard {i}: no rows"
    m = json.load(open(os.path.join(d, "machine.json")))
    assert m["shard"] == [i, 3], m["shard"]
    shard_rows += [(r, m["cpu_model"]) for r in lines[1:]]
    assert open(os.path.join(d, "node")).read().strip() == node
assert merged[0] == shard_header + ",node,cpu", merged[0]
assert len(merged) - 1 == len(shard_rows), (len(merged) - 1, len(shard_rows))
for line, (row, cpu) in zip(merged[1:], shard_rows):
    fields = next(csv.reader([line]))
    assert fields[-2] == node and fields[-1] == cpu, fields[-2:]
    assert ",".join(fields[:-2]) == row, (line, row)
m = json.load(open(os.path.join(study, "machines", node + ".json")))
assert m["node"] == node and m["shards"] == [0, 1, 2] and m["rows"] == len(shard_rows), m
print(f"merged: {len(shard_rows)} rows of 3 shards on {node}")
PY

# The logs show each shard on the node the cluster gave it.
for i in 0 1 2; do grep -q "shard $i/3" "$study/logs/shard_$i.out" || fail "shard $i's log: $(cat "$study/logs/shard_$i.out")"; done

# A study in the same directory again is refused; nothing of the first is lost.
if "$src/bench/slurm/study.sh" --shards 3 --out "$study" --rtb "$rtb" -- --quick >/dev/null 2>"$work/err"; then
  fail "a second study into the same --out was accepted"
fi
grep -q "already holds a study" "$work/err" || fail "second study: $(cat "$work/err")"

# A partial study does not merge: shard 1 without its node file (it did not finish).
partial=$work/partial
mkdir -p "$partial"
cp -r "$study/shards" "$partial/"
rm "$partial/shards/1/node"
if /usr/bin/python3 "$src/bench/slurm/merge.py" "$partial" --shards 3 2>"$work/err"; then
  fail "a partial study merged"
fi
grep -q "shards/1/node: missing" "$work/err" || fail "partial merge: $(cat "$work/err")"
[ ! -e "$partial/bench.csv" ] || fail "a partial merge wrote bench.csv"

# A shard whose machine.json is not JSON, and --shards 0: one line, exit 2, nothing written.
cp "$study/shards/1/node" "$partial/shards/1/node"
printf '{"cpu_model": ' > "$partial/shards/2/machine.json"
status=0
/usr/bin/python3 "$src/bench/slurm/merge.py" "$partial" --shards 3 2>"$work/err" || status=$?
[ "$status" -eq 2 ] && grep -q "shards/2/machine.json: not JSON" "$work/err" ||
  fail "malformed machine.json: exit $status, $(cat "$work/err")"
status=0
/usr/bin/python3 "$src/bench/slurm/merge.py" "$partial" --shards 0 2>"$work/err" || status=$?
[ "$status" -eq 2 ] || fail "merge --shards 0: exit $status"
[ ! -e "$partial/bench.csv" ] || fail "a refused merge wrote bench.csv"

# study.sh's own bad options: one line, exit 2, no job submitted.
x=$work/never
for bad in "--shards abc --out $x" "--shards 0 --out $x" "--shards 5000 --out $x" \
  "--shards 2 --out $x --bogus" "--shards 2" "--shards 2 --out $x --rtb $work/none" "--shards"; do
  status=0
  # shellcheck disable=SC2086 # the options, split as words
  "$src/bench/slurm/study.sh" --rtb "$rtb" $bad >/dev/null 2>"$work/err" || status=$?
  [ "$status" -eq 2 ] && [ "$(wc -l <"$work/err")" -eq 1 ] ||
    fail "study.sh $bad: exit $status, $(cat "$work/err")"
done
[ ! -e "$x" ] || fail "a refused study made its directory"
[ -z "$(squeue -h 2>/dev/null)" ] || fail "jobs left in the queue: $(squeue)"

# plot.py groups by machine: the rows of a second (relabelled) node make a second machine.
/usr/bin/python3 - "$study/bench.csv" "$work/two.csv" <<'PY'
import sys
lines = open(sys.argv[1]).read().splitlines()
out = [lines[0]] + lines[1:] + [l.rsplit(",", 2)[0] + ",other-node,Other CPU" for l in lines[1:]]
open(sys.argv[2], "w").write("\n".join(out) + "\n")
PY
/usr/bin/python3 "$src/bench/plot.py" "$work/two.csv" --out "$work/plots" >/dev/null
[ -f "$work/plots/$node/mtri_vs_triangles.png" ] && [ -f "$work/plots/other-node/tables.md" ] ||
  fail "plot.py made no per-machine plots: $(ls -R "$work/plots")"
[ "$(grep -c '^| ' "$work/plots/machines.md")" -eq 3 ] || fail "machines.md: $(cat "$work/plots/machines.md")"
grep -q "other-node | Other CPU" "$work/plots/machines.md" || fail "machines.md: $(cat "$work/plots/machines.md")"
echo "slurm study: ok"
