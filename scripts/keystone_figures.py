#!/usr/bin/env python3
"""The pictures of docs/keystone.md, from what `rtb keystone --out DIR` wrote.

    build/release/tools/rtb keystone --out out/keystone
    /usr/bin/python3 scripts/keystone_figures.py out/keystone --out docs/images
"""
import argparse
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402


def panel(ax, directory, name, title):
    ax.imshow(mpimg.imread(os.path.join(directory, name)))
    ax.set_title(title, fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir", help="the output directory of rtb keystone")
    ap.add_argument("--out", default="docs/images", help="where the figures go")
    a = ap.parse_args()
    with open(os.path.join(a.dir, "keystone.json")) as f:
        report = json.load(f)
    modes = report["modes"]
    os.makedirs(a.out, exist_ok=True)

    # The dot pattern on the table, per mode, and the frame exact draws.
    fig, ax = plt.subplots(1, 5, figsize=(11, 5.2))
    panel(ax[0], a.dir, "frame_exact.png", "the frame the\nprojector shows\n(exact)")
    for k, mode in enumerate(["none", "paper-printed", "paper", "exact"]):
        m = modes[mode]
        panel(ax[k + 1], a.dir, "window_%s.png" % mode,
              "%s on the table\nmax %.3g mm\n%d of %d dots lost"
              % (mode, m["max_mm"], m["dots"]["missing"],
                 report["pattern"]["columns"] * report["pattern"]["rows"]))
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "keystone_pattern.png"), dpi=72)
    plt.close(fig)

    # Landing error maps, each to its own scale (blue 0 -> red at the max shown).
    fig, ax = plt.subplots(1, 3, figsize=(7.5, 5.2))
    for k, mode in enumerate(["none", "paper-printed", "exact"]):
        m = modes[mode]
        scale = max(0.5, m["max_mm"])
        panel(ax[k], a.dir, "landing_%s.png" % mode,
              "%s: 0 .. %.3g mm\nmean %.3g mm" % (mode, scale, m["mean_mm"]))
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "keystone_landing.png"), dpi=72)
    plt.close(fig)

    # Depth: range used and effective near per z row, over the projector's pixels.
    depth = report["depth"]
    fig, ax = plt.subplots(2, 3, figsize=(10, 5.6))
    for k, z in enumerate(["paper", "normalised", "near-exact"]):
        d = depth[z]
        panel(ax[0][k], a.dir, d["files"]["range"],
              "%s: range used %.3f .. %.3f" % (z, d["range_used"][0], d["range_used"][1]))
        panel(ax[1][k], a.dir, d["files"]["near"],
              "effective near %.3f .. %.3f m" % tuple(d["effective_near_m"]))
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "keystone_depth.png"), dpi=72)
    plt.close(fig)

    # What the eye sees.
    eyes = report["eye"]["viewers"]
    fig, ax = plt.subplots(1, 4, figsize=(9, 5.6))
    panel(ax[0], a.dir, "eye_table.png", "the table image\n(made for the eye)")
    for k, e in enumerate(eyes):
        panel(ax[k + 1], a.dir, e["files"]["difference"],
              "vs %s (%.3g m aside)\n%.2f %% of pixels off" % (
                  e["viewer"].replace("_", " "), e["offset_m"], 100 * e["fraction_off"]))
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "keystone_eye.png"), dpi=72)
    plt.close(fig)


if __name__ == "__main__":
    main()
