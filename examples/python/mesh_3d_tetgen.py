#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Estimate lfs of a 3D PLC, write TetGen's sizing files (NAME.tetgen.poly and its
background mesh NAME.tetgen.b.node/.b.ele/.b.mtr) and mesh them with `tetgen -pqm` (docs/meshers.md, "3D: TetGen and gmsh", and docs/python.md).

Usage: mesh_3d_tetgen.py [INPUT] [FOLDER]
  (default: examples/3d/three-squares.poly, files in ./three-squares-tetgen)
"""
import pathlib
import subprocess
import sys

import numpy as np

import delfs

here = pathlib.Path(__file__).resolve().parent
path = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else here.parent / "3d" / "three-squares.poly"
folder = pathlib.Path(sys.argv[2]) if len(sys.argv) > 2 else pathlib.Path(f"{path.stem}-tetgen")

result = delfs.estimate(path)
written = result.write(folder, sizing="tetgen", svg=False, vtu=False)
print(f"{path.name}: {len(result.vertices)} vertices, {len(result.subsegments)} subsegments; "
      f"sizing from {result.sizing.min():.4g} to {result.sizing.max():.4g}")
for w in written:
    print(f"  wrote {w}")

# TetGen names its output after its input: NAME.tetgen.poly gives NAME.tetgen.1.node and
# NAME.tetgen.1.ele; -m reads the sizes from NAME.tetgen.b.*.
subprocess.run(["tetgen", "-pqmQ", f"{path.stem}.tetgen.poly"], cwd=folder, check=True)


def table(file):
    rows = [l.split("#")[0].split() for l in open(file)]
    rows = [r for r in rows if r]
    return rows[1:1 + int(rows[0][0])]


nodes = np.array([[float(x) for x in r[1:4]] for r in table(folder / f"{path.stem}.tetgen.1.node")])
first = int(table(folder / f"{path.stem}.tetgen.1.node")[0][0])
tets = np.array([[int(x) - first for x in r[1:5]] for r in table(folder / f"{path.stem}.tetgen.1.ele")])
edges = np.linalg.norm(nodes[tets[:, [0, 0, 0, 1, 1, 2]]] - nodes[tets[:, [1, 2, 3, 2, 3, 3]]], axis=2)
size = edges.mean(axis=1)
print(f"tetgen -pqm: {len(nodes)} nodes, {len(tets)} tetrahedra; mean edge length per "
      f"tetrahedron from {size.min():.4g} to {size.max():.4g} (ratio {size.max() / size.min():.0f})")
