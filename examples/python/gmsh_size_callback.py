#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Mesh a PLC with gmsh, sized by delfs: gmsh asks Result.sizing_at for the size at every
point it considers (gmsh.model.mesh.setSizeCallback; docs/meshers.md, "gmsh's size callback").

Usage: gmsh_size_callback.py [INPUT] [FOLDER]
  (default: examples/2d/comb.poly; NAME.geo and NAME.msh in ./NAME-gmsh)

The geometry is delfs's NAME.geo (`--sizing gmsh`): the input's points and segments (2D),
or the volume its faces bound (3D). gmsh's own sizes (from the points' sizes, the
boundary, curvature) are turned off so that only delfs's field sizes the mesh.
"""
import pathlib
import sys
import time

import gmsh
import delfs

here = pathlib.Path(__file__).resolve().parent
path = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else here.parent / "2d" / "comb.poly"
folder = pathlib.Path(sys.argv[2]) if len(sys.argv) > 2 else pathlib.Path(f"{path.stem}-gmsh")

result = delfs.estimate(path)
written = result.write(folder, sizing="gmsh", svg=False, vtu=False)
geo = next(w for w in map(pathlib.Path, written) if w.suffix == ".geo")

calls, in_callback = 0, 0.0


def size(dim, tag, x, y, z, *lc):
    """gmsh's callback: one point per call (gmsh 4.8 passes dim, tag, x, y, z; later
    versions add lc, gmsh's own size)."""
    global calls, in_callback
    start = time.perf_counter()
    h = float(result.sizing_at([[x, y, z]])[0])
    in_callback += time.perf_counter() - start
    calls += 1
    return h


gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.merge(str(geo))
gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
gmsh.model.mesh.setSizeCallback(size)
start = time.perf_counter()
gmsh.model.mesh.generate(result.dimension)
seconds = time.perf_counter() - start
msh = folder / f"{path.stem}.msh"
gmsh.write(str(msh))

kind = 2 if result.dimension == 2 else 4  # 3-node triangles, 4-node tetrahedra
elements = gmsh.model.mesh.getElementsByType(kind)[1].reshape(-1, result.dimension + 1)
gmsh.finalize()
print(f"{path.name}: h from {result.sizing.min():.4g} to {result.sizing.max():.4g}; "
      f"gmsh made {len(elements)} {'triangles' if kind == 2 else 'tetrahedra'} in {seconds:.2f} s, "
      f"calling the size callback {calls} times: {in_callback:.2f} s in it, "
      f"{1e6 * in_callback / max(calls, 1):.1f} us a call")
print(f"wrote {msh}")
