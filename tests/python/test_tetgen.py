# SPDX-License-Identifier: GPL-3.0-or-later
"""scripts/delfs-tetgen: TetGen's mesh of a 3D input graded to delfs's sizes, in rounds of
`tetgen -rqm` with h at TetGen's own nodes (`delfs size-at`), where `tetgen -pqm` with the
background mesh stops on Debian's TetGen 1.5 (docs/meshers.md)."""
import os
import shutil
import subprocess

import numpy as np
import pytest

import delfs
from conftest import BINARY, DATA_DIR, SOURCE_DIR, run_cli

SCRIPT = SOURCE_DIR / "scripts" / "delfs-tetgen"

if shutil.which("tetgen") is None:
    if os.environ.get("CI") == "true":
        raise RuntimeError("tetgen is missing (scripts/install-deps.sh installs it), and CI=true")
    pytest.skip("tetgen is missing (scripts/install-deps.sh installs it)", allow_module_level=True)


def table(path, columns, dtype=float):
    rows = [l.split() for l in open(path) if l.strip() and not l.lstrip().startswith("#")]
    return np.array([[dtype(x) for x in row[1:1 + columns]] for row in rows[1:1 + int(rows[0][0])]])


def mesh(folder, name, source=None, **read):
    """delfs estimate --sizing tetgen (of FOLDER/NAME.poly, or of source), then delfs-tetgen;
    returns (result, stderr, nodes, tets)."""
    r = delfs.estimate(source or str(folder / f"{name}.poly"), **read)
    r.write(folder, name=name, sizing="tetgen", svg=False, vtu=False)
    p = subprocess.run([str(SCRIPT), str(folder / name)], capture_output=True, text=True,
                       env={**os.environ, "DELFS": str(BINARY)})
    assert p.returncode == 0, p.stderr
    nodes = table(folder / f"{name}.tetgen.1.node", 3)
    tets = table(folder / f"{name}.tetgen.1.ele", 4, int) - 1  # TetGen numbers from 1 here
    return r, p.stderr, nodes, tets


def edge_ratios(r, nodes, tets):
    """Every edge of the mesh: its length over h at its midpoint."""
    edges = np.unique(np.sort(np.vstack([tets[:, [i, j]] for i in range(4) for j in range(i + 1, 4)]), axis=1), axis=0)
    length = np.linalg.norm(nodes[edges[:, 0]] - nodes[edges[:, 1]], axis=1)
    return length / r.sizing_at((nodes[edges[:, 0]] + nodes[edges[:, 1]]) / 2)


@pytest.mark.parametrize("example", ["pyramid", "three-squares"])
def test_the_mesh_follows_the_sizes_where_tetgen_pqm_stops(tmp_path, example):
    run_cli("example", example, "-o", tmp_path, "-q")
    r, err, nodes, tets = mesh(tmp_path, example)
    # TetGen's edges are delfs's h: the median edge within 30% of h, 95% under twice it.
    q = edge_ratios(r, nodes, tets)
    assert 0.7 <= np.median(q) <= 1.3, np.median(q)
    assert np.percentile(q, 95) <= 2, np.percentile(q, 95)
    # Graded: the largest tetrahedra far larger than the smallest, as h is.
    assert r.sizing.max() / r.sizing.min() > 5
    # The rounds converged, said so, and left no temporary folder; the .mtr is h at the nodes.
    assert "round 1" in err and "stopped after" not in err
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".delfs-tetgen")]
    # The .mtr is h at the nodes: for a closed input (the pyramid) the background mesh is
    # delfs's own and the sizes are Result.sizing_at's exactly; an open one (the three
    # squares) is boxed, and the box's corners change the interpolation near the hull.
    mtr = np.loadtxt(tmp_path / f"{example}.tetgen.1.mtr", skiprows=1)
    assert len(mtr) == len(nodes) and (mtr > 0).all()
    if example == "pyramid":
        np.testing.assert_array_equal(mtr, r.sizing_at(nodes))
    # More than TetGen's own quality mesh, which knows nothing of the thin spots.
    subprocess.run(["tetgen", "-pqQ", f"{example}.tetgen.poly"], cwd=tmp_path, check=True)
    assert len(nodes) > 2 * len(table(tmp_path / f"{example}.tetgen.1.node", 3))


def test_errors_are_one_sentence(tmp_path):
    p = subprocess.run([str(SCRIPT), str(tmp_path / "none")], capture_output=True, text=True)
    assert p.returncode == 1
    assert p.stderr.strip() == (f"delfs-tetgen: {tmp_path}/none.tetgen.poly is missing; run delfs estimate "
                                "INPUT --sizing tetgen first (it writes NAME.tetgen.poly and NAME.tetgen.b.*).")
    for args, message in (([ "--rounds", "0"], "--rounds: must be a whole number of 1 or more, not '0'."),
                          (["--switches", "pq"], "--switches: give quality switches only")):
        p = subprocess.run([str(SCRIPT), *args, "x"], capture_output=True, text=True)
        assert p.returncode == 1 and message in p.stderr, p.stderr
    # delfs size-at: the count of sizes must match the points.
    (tmp_path / "b.node").write_text("2 3 0 0\n1 0 0 0\n2 1 0 0\n")
    (tmp_path / "b.mtr").write_text("3 1\n0.1\n0.1\n0.1\n")
    p = run_cli("size-at", tmp_path / "b", tmp_path / "b.node", check=False)
    assert p.returncode != 0
    assert p.stderr.strip() == f"delfs: error: {tmp_path}/b.mtr:1: has 3 sizes for the 2 points of {tmp_path}/b.node."
    (tmp_path / "b.mtr").write_text("2 1\n0.1\n-0.1\n")
    p = run_cli("size-at", tmp_path / "b", tmp_path / "b.node", check=False)
    assert p.returncode != 0 and "gives point 2 the size -0.1; sizes are positive and finite." in p.stderr


@pytest.mark.needs_data
def test_a_cube_from_an_off_file(tmp_path):
    # cube.off merged: `tetgen -pqm` with the background mesh stops here (scoutpoint).
    r, err, nodes, tets = mesh(tmp_path, "cube", str(DATA_DIR / "3d" / "cube.off"), merge_coplanar=True)
    q = edge_ratios(r, nodes, tets)
    assert 0.7 <= np.median(q) <= 1.3 and np.percentile(q, 95) <= 2
    assert len(tets) > 100


def test_a_part_turned_off_the_axes_and_written_in_decimal(tmp_path):
    # An L-shaped prism turned by 0.7 rad about a tilted axis and written with 12 digits, as
    # other programs write parts: its faces are planar only up to rounding, delfs's
    # background mesh has flat slivers, and `tetgen -pqm` stops on it (scoutpoint); the
    # rounds mesh it to the sizes.
    corners = np.array([[0, 0], [4, 0], [4, 2], [2, 2], [2, 6], [0, 6]], dtype=float)
    points = np.vstack([np.c_[corners, np.zeros(6)], np.c_[corners, np.full(6, 2.0)]])
    axis = np.array([0.3, -0.5, 0.81]) / np.linalg.norm([0.3, -0.5, 0.81])
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    turned = points @ (np.eye(3) + np.sin(0.7) * k + (1 - np.cos(0.7)) * k @ k).T
    text = "12 3 0 0\n" + "".join(f"{i + 1} {x:.12g} {y:.12g} {z:.12g}\n" for i, (x, y, z) in enumerate(turned))
    text += "8 0\n6 1 2 3 4 5 6\n6 7 8 9 10 11 12\n" + "".join(
        f"4 {i + 1} {(i + 1) % 6 + 1} {(i + 1) % 6 + 7} {i + 7}\n" for i in range(6)) + "0\n0\n"
    (tmp_path / "L.smesh").write_text(text)
    r, err, nodes, tets = mesh(tmp_path, "L", str(tmp_path / "L.smesh"))
    q = edge_ratios(r, nodes, tets)
    assert 0.7 <= np.median(q) <= 1.3 and np.percentile(q, 95) <= 2, (np.median(q), np.percentile(q, 95))
    assert len(tets) > 1000
