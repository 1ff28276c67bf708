#!/usr/bin/python3
"""Merges the shards of an rtb bench study (bench/slurm/study.sh) into one CSV.

    bench/slurm/merge.py STUDY --shards N

Reads STUDY/shards/<i>/ for i = 0 .. N-1 (each rtb bench --shard i/N's bench_<i>of<N>.csv and
machine.json, and the node it ran on), and writes
  STUDY/bench.csv               every shard's rows, shard by shard, each line as rtb wrote it
                                with two columns added: node and cpu (the CPU model)
  STUDY/machines/<node>.json    one per node: its machine.json, with the node and its shards
All or nothing: a missing or partial shard, or shards that disagree on the columns, is one
line naming the shard and exit 2, and nothing is written. bench/plot.py groups the merged
rows by machine.
"""
import argparse
import csv
import io
import json
import os
import sys
import tempfile


class Bad(Exception):
    pass


def field(value):
    """A CSV field as csv.writer writes it (quoted only when it must be)."""
    s = io.StringIO()
    csv.writer(s, lineterminator="").writerow([value])
    return s.getvalue()


def read_shard(study, i, n):
    d = os.path.join(study, "shards", str(i))
    paths = {"csv": os.path.join(d, f"bench_{i}of{n}.csv" if n > 1 else "bench.csv"),
             "machine": os.path.join(d, "machine.json"), "node": os.path.join(d, "node")}
    for what, p in paths.items():
        if not os.path.isfile(p):
            raise Bad(f"{p}: missing (shard {i} of {n} did not finish)")
    with open(paths["node"]) as f:
        node = f.read().strip()
    if not node:
        raise Bad(f"{paths['node']}: empty")
    with open(paths["machine"]) as f:
        try:
            machine = json.load(f)
        except json.JSONDecodeError as e:
            raise Bad(f"{paths['machine']}: not JSON ({e})")
    if machine.get("shard") != [i, n]:
        raise Bad(f"{paths['machine']}: shard is {machine.get('shard')}, expected [{i}, {n}]")
    with open(paths["csv"], newline="") as f:
        lines = f.read().splitlines()
    if not lines:
        raise Bad(f"{paths['csv']}: empty")
    if machine.get("rows") != len(lines) - 1:
        raise Bad(f"{paths['csv']}: {len(lines) - 1} rows, machine.json says {machine.get('rows')}")
    return {"node": node, "machine": machine, "header": lines[0], "rows": lines[1:], "csv": paths["csv"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("study")
    ap.add_argument("--shards", type=int, required=True)
    a = ap.parse_args()
    if a.shards < 1:
        print("merge.py: --shards: expected a number >= 1", file=sys.stderr)
        return 2
    try:
        shards = [read_shard(a.study, i, a.shards) for i in range(a.shards)]
        header = shards[0]["header"]
        for s in shards:
            if s["header"] != header:
                raise Bad(f"{s['csv']}: its columns differ from shard 0's")
    except Bad as e:
        print(f"merge.py: {e}", file=sys.stderr)
        return 2

    out = [header + ",node,cpu"]
    machines = {}
    for i, s in enumerate(shards):
        cpu = s["machine"].get("cpu_model", "unknown")
        out += [f"{row},{field(s['node'])},{field(cpu)}" for row in s["rows"]]
        m = machines.setdefault(s["node"], dict(s["machine"], node=s["node"], shards=[]))
        m["shards"].append(i)
        m["rows"] = sum(len(shards[k]["rows"]) for k in m["shards"])
    for m in machines.values():
        m.pop("shard", None)

    # Written under temporary names, then renamed: nothing half written.
    os.makedirs(os.path.join(a.study, "machines"), exist_ok=True)
    done = []
    def put(path, text):
        fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path), prefix=".merge-")
        with os.fdopen(fd, "w") as f:
            f.write(text)
        done.append((tmp, path))
    put(os.path.join(a.study, "bench.csv"), "\n".join(out) + "\n")
    for node, m in machines.items():
        safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in node)
        put(os.path.join(a.study, "machines", f"{safe}.json"), json.dumps(m, indent=2) + "\n")
    for tmp, path in done:
        os.replace(tmp, path)
    print(f"merge.py: {a.shards} shards, {len(out) - 1} rows from {len(machines)} "
          f"node{'s' if len(machines) != 1 else ''} -> {os.path.join(a.study, 'bench.csv')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
