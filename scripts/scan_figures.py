#!/usr/bin/python3
"""Slices of the mummy's CT scan for docs/scene.md, from what `rtb phantom` writes.

  rtb phantom --out phantom && scripts/scan_figures.py phantom docs/images/scan_slices.png

Reads the gzip-encoded NRRD files (attached header) with numpy alone.
"""
import gzip
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def read_nrrd(path):
    with open(path, "rb") as f:
        data = f.read()
    head, _, body = data.partition(b"\n\n")
    fields = {}
    for line in head.decode().splitlines()[1:]:
        if line.startswith("#") or ":" not in line:
            continue
        key, _, value = line.partition(":")
        fields[key.strip()] = value.strip().lstrip("=").strip()
    sizes = [int(s) for s in fields["sizes"].split()]
    dtype = {"short": "<i2", "uchar": "u1", "unsigned char": "u1"}[fields["type"]]
    raw = gzip.decompress(body) if fields["encoding"] == "gzip" else body
    # i fastest: numpy's last axis
    return np.frombuffer(raw, dtype=dtype).reshape(sizes[::-1]), fields


def main(folder, out):
    hu, f = read_nrrd(f"{folder}/volume.nrrd")  # [k, j, i]
    nk, nj, ni = hu.shape
    dirs = [[float(x) for x in d.strip("()").split(",")] for d in f["space directions"].split()]
    si, sj, sk = dirs[0][0], dirs[1][1], dirs[2][2]
    origin_s = float(f["space origin"].strip("()").split(",")[2])
    k_of = lambda y_m: int(round((y_m * 1000 - origin_s) / sk))  # body y (m) -> slice
    window = dict(cmap="gray", vmin=-1000, vmax=1500)
    fig, ax = plt.subplots(1, 5, figsize=(13, 5.2), gridspec_kw=dict(width_ratios=[1, 1, 1, 1.1, 1.1]))
    for a, (name, y) in zip(ax[:3], [("head, y = 0.42 m", 0.42), ("chest, y = 0.17 m", 0.17),
                                      ("knees, y = -0.29 m", -0.29)]):
        a.imshow(hu[k_of(y)], extent=[0, ni * si, nj * sj, 0], **window)  # anterior up
        a.set_title(f"axial: {name}", fontsize=9)
        a.set_xlabel("i (mm)", fontsize=8)
    ax[3].imshow(hu[:, nj // 2 + 8, :][::-1], extent=[0, ni * si, 0, nk * sk], aspect="equal", **window)
    ax[3].set_title("coronal (j = {})".format(nj // 2 + 8), fontsize=9)
    ax[4].imshow(hu[:, :, ni // 2][::-1].T[::-1].T, extent=[0, nj * sj, 0, nk * sk], aspect="equal", **window)
    ax[4].set_title("sagittal, midline", fontsize=9)
    for a in ax:
        a.tick_params(labelsize=7)
    fig.suptitle(f"The synthetic scan: {ni} x {nj} x {nk} voxels of {si:.2f} x {sj:.2f} x {sk:.2f} mm, "
                 "Hounsfield units from -1000 (black) to 1500 (white)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=80)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
