#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Estimate lfs of a 2D PLC and draw the final mesh with each input point coloured by
N(q0)/lfs(q0), the ratio Theorems 1-3 bound between 1/2 and sqrt(2) (docs/python.md, "Using delfs
from Python").

Usage: estimate_2d_plot.py [INPUT.poly] [OUTPUT.png]
  (default: examples/2d/comb.poly, written to comb-ratio.png in the current folder)
"""
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # files only; no window needed
import matplotlib.pyplot as plt
from matplotlib.collections import LineCollection

import delfs

here = pathlib.Path(__file__).resolve().parent
path = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else here.parent / "2d" / "comb.poly"
png = pathlib.Path(sys.argv[2]) if len(sys.argv) > 2 else pathlib.Path(f"{path.stem}-ratio.png")

plc = delfs.read(path)
result = delfs.estimate(plc)
check = delfs.check(plc, result)  # lfs(q0) by brute force, and the theorem bounds
ratio = result.estimates / check["lfs"]

v = result.vertices
fig, ax = plt.subplots(figsize=(10, 4), dpi=120)
ax.triplot(v[:, 0], v[:, 1], result.triangles, color="0.75", linewidth=0.3)
ax.add_collection(LineCollection(v[result.subsegments], colors="black", linewidths=1.2))
inserted = v[result.input_points:]
ax.scatter(inserted[:, 0], inserted[:, 1], s=6, c="white", edgecolors="black", linewidths=0.3, zorder=2)
dots = ax.scatter(plc.points[:, 0], plc.points[:, 1], c=ratio, cmap="viridis",
                  vmin=0.5, vmax=math.sqrt(2), s=28, edgecolors="black", linewidths=0.4, zorder=3)
fig.colorbar(dots, ax=ax, shrink=0.8, label="N(q0) / lfs(q0)\n(bounds 1/2 and sqrt 2)")
ax.set_aspect("equal")
ax.set_title(f"{path.name}: {len(v)} vertices, N/lfs from {ratio.min():.3f} to {ratio.max():.3f}")
fig.tight_layout()
fig.savefig(png)
print(f"{path.name}: {len(plc.points)} input points, {len(v)} vertices; "
      f"N/lfs in [{ratio.min():.4f}, {ratio.max():.4f}], bounds hold: {check['all_hold']}")
print(f"wrote {png}")
