#!/usr/bin/python3
"""Plots of a benchmark CSV written by `rtb bench` (docs/benchmarks.md).

    bench/plot.py out/bench/bench.csv [more.csv ...] --out DIR

Several CSVs (shards) are read as one. Writes into DIR:
  mtri_vs_triangles.png   million triangles per second against triangle count, log-log,
                          per backend (the phantom at 1024x768, Lambert)
  ms_vs_resolution.png    ms per frame against resolution, per backend
  speedup_llvmpipe.png    ours' speed-up over llvmpipe against triangle count
  threads.png             ours' frame rate against threads, per ISA
  isa.png                 ours per ISA at the machine's cores
  tables.md               the tables of docs/benchmarks.md
  machines.md             for a study's merged CSV (bench/slurm/merge.py: node and cpu columns):
                          each machine's headline, ours beside llvmpipe; with several machines
                          every plot above is made per machine, in DIR/<node>/
Uses Debian's python3-matplotlib (run with /usr/bin/python3).
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLORS = {"ours": "#d62728", "llvmpipe": "#1f77b4", "softpipe": "#9467bd", "embree": "#2ca02c"}


def read(paths):
    rows = []
    for p in paths:
        with open(p, newline="") as f:
            for r in csv.DictReader(f):
                for k in ("triangles", "width", "height", "threads", "group"):
                    r[k] = int(r[k])
                for k in ("ms_median", "ms_min", "ms_max", "mtri_per_s", "mpix_per_s"):
                    r[k] = float(r[k])
                rows.append(r)
    return rows


def timing(r):
    """The row that is a backend's frame time: a frame, or Embree's trace."""
    return r["phase"] in ("frame", "trace")


def first_group(rows, keep, key):
    """The rows that `keep` accepts, each key taken from the first group that has it, so that
    what one plot or table row compares was measured side by side in one group."""
    chosen = {}
    for r in rows:
        if keep(r):
            chosen.setdefault(key(r), r["group"])
    return [r for r in rows if keep(r) and chosen[key(r)] == r["group"]]


def thread_groups(rows):
    """The groups that measure ours alone in several configurations (threads x ISA)."""
    ours, others = {}, set()
    for r in rows:
        if r["backend"] == "ours" and r["phase"] == "frame" and r["features"] == "lambert":
            ours[r["group"]] = ours.get(r["group"], 0) + 1
        elif r["backend"] != "ours":
            others.add(r["group"])
    return {g for g, count in ours.items() if count > 1 and g not in others}


def finish(fig, ax, out, name, xlabel, ylabel, title, logy=True, grid="both"):
    ax.set_xscale("log")
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, which=grid, alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, out, name)


def save(fig, out, name):
    path = os.path.join(out, name)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print("wrote", path)


def largest_threads(rows, backend):
    ts = [r["threads"] for r in rows if r["backend"] == backend]
    return max(ts) if ts else None


def machine_of(r):
    """The machine a row was measured on: its node and CPU (a study's merged CSV), or one
    machine for a CSV of one run."""
    return (r.get("node", ""), r.get("cpu", ""))


def write_machines(rows, path):
    """One line per machine: the headline (the paper's scene) side by side, ours and llvmpipe."""
    lines = ["| node | CPU | rows | ours, ms (headline) | llvmpipe, ms | ratio |", "|---|---|---|---|---|---|"]
    for m in sorted({machine_of(r) for r in rows}):
        rs = [r for r in rows if machine_of(r) == m]
        head = first_group(rs, lambda r: timing(r) and r["scene"] == "phantom"
                           and r["features"] == "lambert+clip2+keystone" and r["width"] == 1024
                           and r["height"] == 768, lambda r: (r["backend"], r["threads"]))
        ours = max((r for r in head if r["backend"] == "ours"), key=lambda r: r["threads"], default=None)
        lp = next((r for r in head if r["backend"] == "llvmpipe"), None)
        ratio = f"{lp['ms_median'] / ours['ms_median']:.2f}" if ours and lp else "-"
        lines.append(f"| {m[0] or '-'} | {m[1] or '-'} | {len(rs)} | {fmt_ms(ours) if ours else '-'} | "
                     f"{fmt_ms(lp) if lp else '-'} | {ratio} |")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("csv", nargs="+")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    rows = read(a.csv)
    os.makedirs(a.out, exist_ok=True)
    machines = sorted({machine_of(r) for r in rows})
    if any(m != ("", "") for m in machines):
        write_machines(rows, os.path.join(a.out, "machines.md"))
    if len(machines) == 1:
        plot_all(rows, a.out)
        return 0
    # Several machines (a study across a cluster): each its own plots, in a folder per node.
    for m in machines:
        sub = os.path.join(a.out, "".join(c if c.isalnum() or c in "-_." else "_" for c in m[0] or "unknown"))
        os.makedirs(sub, exist_ok=True)
        plot_all([r for r in rows if machine_of(r) == m], sub)
    return 0


def plot_all(rows, out):
    """Every plot and table of one machine's rows into `out`."""
    n = max(r["threads"] for r in rows if r["backend"] == "ours")
    order = ["scalar", "sse4", "avx2", "avx512"]
    best = max((r["isa"] for r in rows if r["backend"] == "ours"), key=order.index)
    main = lambda r: r["backend"] != "ours" or (r["threads"] == n and r["isa"] == best)
    def triangle_sweep(features):
        """The triangle-count rows at 1024x768 with these features, one group per count."""
        return first_group(rows, lambda r: timing(r) and main(r) and r["features"] == features
                           and r["width"] == 1024 and r["height"] == 768
                           and r["scene"] in ("phantom", "sphere"),
                           lambda r: (r["scene"], r["triangles"]))
    sweep = triangle_sweep("lambert")

    # Mtri/s against triangle count; the culled rows dotted.
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for rs, culled in ((sweep, False), (triangle_sweep("lambert+cull"), True)):
        for (backend, scene), marker in [((b, s), m) for b in COLORS for s, m in (("phantom", "o"), ("sphere", "s"))]:
            pts = sorted((r["triangles"], r["mtri_per_s"]) for r in rs
                         if r["backend"] == backend and r["scene"] == scene)
            if not pts:
                continue
            if culled:
                ax.plot(*zip(*pts), marker=marker, color=COLORS[backend], alpha=0.5, linestyle=":",
                        markerfacecolor="none", label=f"{backend}, {scene}, back faces culled")
            else:
                ax.plot(*zip(*pts), marker=marker, color=COLORS[backend],
                        linestyle="-" if scene == "phantom" else "--", label=f"{backend}, {scene}")
    finish(fig, ax, out, "mtri_vs_triangles.png", "triangles", "million triangles per second",
           f"1024x768, Lambert, {n} threads (Embree: trace)")

    # Speed-up over llvmpipe.
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for scene, marker in (("phantom", "o"), ("sphere", "s")):
        ours = {r["triangles"]: r["ms_median"] for r in sweep if r["backend"] == "ours" and r["scene"] == scene}
        lp = {r["triangles"]: r["ms_median"] for r in sweep if r["backend"] == "llvmpipe" and r["scene"] == scene}
        pts = sorted((t, lp[t] / ours[t]) for t in ours if t in lp)
        if pts:
            ax.plot(*zip(*pts), marker=marker, label=scene)
    ax.axhline(5, color="grey", linestyle=":", label="aim: 5x")
    finish(fig, ax, out, "speedup_llvmpipe.png", "triangles", "llvmpipe ms / ours ms",
           f"ours' speed-up over llvmpipe (1024x768, Lambert, {n} threads)", logy=False)

    # ms per frame against resolution (the phantom, Lambert).
    fig, ax = plt.subplots(figsize=(7, 4.5))
    res = first_group(rows, lambda r: timing(r) and main(r) and r["scene"] == "phantom"
                      and r["features"] == "lambert" and 124000 < r["triangles"] < 125000,
                      lambda r: (r["width"], r["height"]))
    for backend in COLORS:
        pts = sorted((r["width"] * r["height"] / 1e6, r["ms_median"]) for r in res if r["backend"] == backend)
        if len(pts) > 1:
            ax.plot(*zip(*pts), marker="o", color=COLORS[backend], label=backend)
    finish(fig, ax, out, "ms_vs_resolution.png", "megapixels (640x480 .. 3840x2160)",
           "ms per frame", "the phantom (124,366 triangles), Lambert")

    # Threads and ISA (ours alone).
    ti = [r for r in rows if r["group"] in thread_groups(rows)]
    isas = [i for i in ("scalar", "sse4", "avx2", "avx512") if any(r["isa"] == i for r in ti)]
    for scene in ("phantom", "sphere"):
        fig, ax = plt.subplots(figsize=(6, 4))
        for isa in isas:
            pts = sorted({r["threads"]: 1000 / r["ms_median"] for r in ti if r["isa"] == isa and r["scene"] == scene}.items())
            if len(pts) > 1:
                ax.plot(*zip(*pts), marker="o", label=isa)
        tri = next((r["triangles"] for r in ti if r["scene"] == scene), 0)
        ax.set_xlabel("threads")
        ax.set_ylabel("frames per second")
        ax.set_title(f"ours: thread scaling, {scene} ({tri:,} triangles)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        save(fig, out, f"threads_{scene}.png")
    fig, ax = plt.subplots(figsize=(6, 4))
    width = 0.38
    for k, scene in enumerate(("phantom", "sphere")):
        vals = []
        for isa in isas:
            m = [r["mtri_per_s"] for r in ti if r["isa"] == isa and r["scene"] == scene and r["threads"] == n]
            vals.append(m[0] if m else 0)
        ax.bar([i + (k - 0.5) * width for i in range(len(isas))], vals, width, label=scene)
    ax.set_xticks(range(len(isas)))
    ax.set_xticklabels(isas)
    ax.set_ylabel("million triangles per second")
    ax.set_title(f"ours per ISA, {n} threads, 1024x768, Lambert")
    ax.legend(fontsize=8)
    save(fig, out, "isa.png")
    write_tables(rows, n, os.path.join(out, "tables.md"))
    return None


def fmt_ms(r):
    return f"{r['ms_median']:.2f} ({r['ms_min']:.2f}-{r['ms_max']:.2f})"


def write_tables(rows, n, path):
    t = [r for r in rows if timing(r)]
    lines = []

    def peers_table(title, groups, key_name, key):
        lines.append(f"### {title}\n")
        lines.append(f"| {key_name} | triangles | ours ms | llvmpipe ms | Embree trace ms | softpipe ms "
                     "| ours Mtri/s | llvmpipe Mtri/s | ours / llvmpipe | ours / Embree |")
        lines.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        for g in groups:
            rs = {r["backend"]: r for r in g}
            o, l, e, s = rs.get("ours"), rs.get("llvmpipe"), rs.get("embree"), rs.get("softpipe")
            if not o:
                continue
            lines.append("| {} | {:,} | {} | {} | {} | {} | {:.1f} | {} | {} | {} |".format(
                key(o), o["triangles"], fmt_ms(o), fmt_ms(l) if l else "-", fmt_ms(e) if e else "-",
                fmt_ms(s) if s else "-", o["mtri_per_s"], f"{l['mtri_per_s']:.2f}" if l else "-",
                f"{l['ms_median'] / o['ms_median']:.1f}x" if l else "-",
                f"{e['ms_median'] / o['ms_median']:.1f}x" if e else "-"))
        lines.append("")

    threads = thread_groups(rows)
    order = ["scalar", "sse4", "avx2", "avx512"]
    best = max((r["isa"] for r in rows if r["backend"] == "ours"), key=order.index)

    def groups_of(pred):
        """One table row per group: the rows that were measured side by side."""
        out = {}
        for r in t:
            if pred(r) and r["group"] not in threads \
                    and (r["backend"] != "ours" or (r["threads"] == n and r["isa"] == best)):
                out.setdefault(r["group"], []).append(r)
        return sorted(out.values(), key=lambda g: (g[0]["scene"], g[0]["triangles"],
                                                   g[0]["width"] * g[0]["height"], g[0]["features"]))

    std = lambda r: r["width"] == 1024 and r["height"] == 768 and r["features"] == "lambert"
    peers_table("Triangle count: the phantom (1024x768, Lambert)",
                groups_of(lambda r: std(r) and r["scene"] == "phantom"), "scene", lambda r: "phantom")
    peers_table("Triangle count: spheres (1024x768, Lambert)",
                groups_of(lambda r: std(r) and r["scene"] == "sphere"), "scene", lambda r: "sphere")
    culledRows = lambda r: r["width"] == 1024 and r["height"] == 768 and r["features"] == "lambert+cull"
    peers_table("Triangle count, back faces culled (1024x768, Lambert, ours and llvmpipe)",
                groups_of(lambda r: culledRows(r) and r["scene"] in ("phantom", "sphere")), "scene",
                lambda r: r["scene"])
    peers_table("Resolution: the phantom (124,366 triangles, Lambert)",
                groups_of(lambda r: r["scene"] == "phantom" and r["features"] == "lambert" and 124000 < r["triangles"] < 125000),
                "size", lambda r: f"{r['width']}x{r['height']}")
    peers_table("Features: the phantom (124,366 triangles, 1024x768)",
                groups_of(lambda r: r["scene"] == "phantom" and r["width"] == 1024 and 124000 < r["triangles"] < 125000),
                "features", lambda r: r["features"])
    peers_table("Real meshes (1024x768, Lambert)",
                groups_of(lambda r: std(r) and r["scene"].endswith(".off")), "mesh", lambda r: os.path.basename(r["scene"]))

    lines.append("### Threads and ISA: ours alone (1024x768, Lambert)\n")
    lines.append("| scene | triangles | isa | threads | ms median (min-max) | Mtri/s | fps |")
    lines.append("|---|---:|---|---:|---:|---:|---:|")
    ti = [r for r in t if r["group"] in threads]
    for r in sorted(ti, key=lambda r: (r["scene"], order.index(r["isa"]), r["threads"])):
        lines.append(f"| {r['scene']} | {r['triangles']:,} | {r['isa']} | {r['threads']} | {fmt_ms(r)} | "
                     f"{r['mtri_per_s']:.1f} | {1000 / r['ms_median']:.1f} |")
    lines.append("")
    lines.append("### Set-up and readback, apart\n")
    lines.append("| backend | phase | scene | triangles | size | ms median (min-max) |")
    lines.append("|---|---|---|---:|---|---:|")
    for r in rows:
        if r["phase"] in ("build", "readback") and r["features"] == "lambert" and r["scene"] == "phantom" \
                and (r["triangles"] in (124366,) or r["triangles"] > 4000000):
            lines.append(f"| {r['backend']} | {r['phase']} | {r['scene']} | {r['triangles']:,} | "
                         f"{r['width']}x{r['height']} | {fmt_ms(r)} |")
    lines.append("")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    print("wrote", path)


if __name__ == "__main__":
    sys.exit(main())
