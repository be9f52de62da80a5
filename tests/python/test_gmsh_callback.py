# SPDX-License-Identifier: GPL-3.0-or-later
"""gmsh sized by delfs through gmsh.model.mesh.setSizeCallback and Result.sizing_at (the
recipe of examples/python/gmsh_size_callback.py), in 2D (examples/2d/comb.poly) and 3D
(the L-shaped part L.smesh of the real files; the paper's pyramid example makes a mesh
of minutes, too long for a test): the mesh exists, only the
callback sizes it, and its edges follow the field: near the smallest h they are several
times shorter than far from it, and nearly all are at most twice h at their midpoints."""
import pathlib

import gmsh
import numpy as np
import pytest

import delfs
from conftest import DATA_DIR, SOURCE_DIR


def mesh_with_callback(result, folder):
    """gmsh's mesh of delfs's NAME.geo sized by the callback only: (nodes (n, 3), cells
    (m, dim + 1) as node indices, number of callback calls)."""
    written = result.write(folder, sizing="gmsh", svg=False, vtu=False)
    geo = next(p for p in map(pathlib.Path, written) if p.suffix == ".geo")
    calls = [0]

    def size(dim, tag, x, y, z, *lc):
        calls[0] += 1
        return float(result.sizing_at([[x, y, z]])[0])

    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.merge(str(geo))
        gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
        gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
        gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
        gmsh.model.mesh.setSizeCallback(size)
        gmsh.model.mesh.generate(result.dimension)
        tags, coords, _ = gmsh.model.mesh.getNodes()
        kind = 2 if result.dimension == 2 else 4  # 3-node triangles, 4-node tetrahedra
        cells = gmsh.model.mesh.getElementsByType(kind)[1].reshape(-1, result.dimension + 1)
    finally:
        gmsh.finalize()
    index = np.zeros(int(tags.max()) + 1, dtype=np.int64)
    index[tags.astype(np.int64)] = np.arange(len(tags))
    return coords.reshape(-1, 3), index[cells.astype(np.int64)], calls[0]


def edges_of(cells):
    k = cells.shape[1]
    pairs = [(i, j) for i in range(k) for j in range(i + 1, k)]
    e = np.sort(np.vstack([cells[:, p] for p in pairs]), axis=1)
    return np.unique(e, axis=0)


def follows_the_field(result, nodes, cells, name):
    """The measured criteria; returns the figures for the message."""
    e = edges_of(cells)
    a, b = nodes[e[:, 0]], nodes[e[:, 1]]
    length = np.linalg.norm(b - a, axis=1)
    mid = (a + b) / 2
    h = result.sizing_at(mid if result.dimension == 3 else mid[:, :2])
    ratio = length / h
    # Near the smallest h (within 3 h_min of its vertex) against far from it (h there at
    # least 4 times h_min): the edges' lengths follow the field's contrast.
    v = result.vertices if result.dimension == 3 else np.c_[result.vertices, np.zeros(len(result.vertices))]
    thinnest = v[np.argmin(result.sizing)]
    hmin = result.sizing.min()
    near = np.linalg.norm(mid - thinnest, axis=1) < 3 * hmin
    far = h > 4 * hmin
    figures = (f"{name}: {len(cells)} cells, {len(e)} edges; edge/h median {np.median(ratio):.2f}, "
               f"95th percentile {np.percentile(ratio, 95):.2f}, above 2: {np.mean(ratio > 2):.3%}; "
               f"median edge near the smallest h {np.median(length[near]):.4g} ({near.sum()} edges), "
               f"far {np.median(length[far]):.4g} ({far.sum()} edges)")
    print(figures)
    assert near.sum() >= 3 and far.sum() >= 10, figures
    assert np.median(length[near]) < 0.5 * np.median(length[far]), figures
    assert 0.5 < np.median(ratio) < 1.5, figures
    assert np.mean(ratio > 2) < 0.02, figures
    return figures


def test_2d_comb(tmp_path):
    r = delfs.estimate(SOURCE_DIR / "examples" / "2d" / "comb.poly")
    nodes, cells, calls = mesh_with_callback(r, tmp_path)
    assert len(cells) > 500 and calls > len(nodes)
    assert np.all(nodes[:, 2] == 0)
    follows_the_field(r, nodes, cells, "comb.poly")


@pytest.mark.needs_data
def test_3d_real_part(tmp_path):
    r = delfs.estimate(DATA_DIR / "3d" / "L.smesh")
    nodes, cells, calls = mesh_with_callback(r, tmp_path)
    assert len(cells) > 500 and calls > len(nodes)
    # Every node inside the part's bounding box (a volume mesh of the part, not of a box).
    lo, hi = r.vertices.min(axis=0), r.vertices.max(axis=0)
    assert np.all(nodes >= lo - 1e-9) and np.all(nodes <= hi + 1e-9)
    follows_the_field(r, nodes, cells, "L.smesh")
