# SPDX-License-Identifier: GPL-3.0-or-later
"""delfs.estimate from Python: the arrays against the theorem bounds, delfs.check and the
command line's files (identical numbers for the same input and options); write() against
the command line's files; to_meshio() through a .vtu file; budgets; progress; the GIL."""
import json
import math
import pathlib

import meshio
import numpy as np
import pytest

import delfs
from conftest import DATA_DIR, SOURCE_DIR, fine_plc, other_threads_run_during, run_cli

COMB = SOURCE_DIR / "examples" / "2d" / "comb.poly"
THREE_SQUARES = SOURCE_DIR / "examples" / "3d" / "three-squares.poly"
SQRT2 = math.sqrt(2)
SLACK = 1e-9  # delfs's kCheckSlack: a ratio within 1e-9 of its bound is on it


def records(path):
    """The records of a Triangle/TetGen file, without comments and blank lines."""
    out = []
    for line in open(path):
        fields = line.split("#")[0].split()
        if fields:
            out.append(fields)
    return out


def table(path, columns, kind=float):
    """Rows 1..count of a Triangle/TetGen file, the given columns, as an array."""
    rows = records(path)
    count = int(rows[0][0])
    return np.array([[kind(r[c]) for c in columns] for r in rows[1:1 + count]])


def nearest_neighbour_distances(vertices, count):
    """N(q0) by brute force with numpy: each of the first `count` vertices to all others."""
    out = []
    for i in range(count):
        d = np.sqrt(((vertices - vertices[i]) ** 2).sum(axis=1))
        d[i] = np.inf
        out.append(d.min())
    return np.array(out)


@pytest.fixture(scope="module")
def comb():
    plc = delfs.read(COMB)
    return plc, delfs.estimate(plc)


@pytest.fixture(scope="module")
def three_squares():
    plc = delfs.read(THREE_SQUARES)
    return plc, delfs.estimate(plc)


def test_2d_result_arrays_describe_the_final_mesh(comb):
    plc, r = comb
    n = len(plc.points)
    assert r.dimension == 2 and r.status == "complete" and not r.partial and r.stop_message == ""
    assert r.input_points == n
    v = r.vertices
    assert v.shape[1] == 2 and len(v) > n
    np.testing.assert_array_equal(v[:n], plc.points)  # input points first, in input order
    assert (r.kinds[:n] == 0).all() and (r.kinds[n:] == 1).all()
    np.testing.assert_array_equal(r.features[:n], np.arange(n))
    # Every inserted vertex lies on the segment its label names (labels, not coordinates,
    # say where a vertex lives; here we only confirm the geometry agrees).
    for i in range(n, len(v)):
        a, b = plc.points[plc.segments[r.features[i]]]
        cross = (b[0] - a[0]) * (v[i][1] - a[1]) - (b[1] - a[1]) * (v[i][0] - a[0])
        assert abs(cross) <= 1e-12 * np.dot(b - a, b - a)
    # Subsegments cover each input segment from its first end to its last.
    subs, owner = r.subsegments, r.subsegment_segments
    for s in range(len(plc.segments)):
        chain = subs[owner == s]
        assert chain[0][0] == plc.segments[s][0] and chain[-1][1] == plc.segments[s][1]
        np.testing.assert_array_equal(chain[1:, 0], chain[:-1, 1])
    assert r.triangles.shape[1] == 3 and len(r.triangles) > 0
    assert r.face_triangles.shape == (0, 3) and r.tetrahedra.shape == (0, 4)
    # N(q0) is the distance to the nearest other vertex (brute force here).
    np.testing.assert_allclose(r.estimates, nearest_neighbour_distances(v, n), rtol=1e-15)
    np.testing.assert_allclose(r.estimates, np.linalg.norm(v[r.nearest] - v[:n], axis=1), rtol=1e-15)
    assert r.sizing.shape == (len(v),) and r.spacing.shape == (len(v),)
    np.testing.assert_array_equal(r.spacing[:n], r.estimates)  # s(q0) = N(q0) in 2D
    assert (r.sizing <= r.spacing * (1 + 1e-12)).all()  # h <= s
    assert [s[:2] for s in r.steps] == [("0", n), ("refine", len(v))]


def test_2d_theorem_bounds_hold_on_the_arrays_and_agree_with_check(comb):
    plc, r = comb
    c = delfs.check(plc, r)
    assert c["dimension"] == 2 and c["all_hold"]
    np.testing.assert_allclose(c["estimates"], r.estimates, rtol=1e-15)
    ratio = r.estimates / c["lfs"]
    # Theorems 2 and 3: lfs/2 <= N(q0) <= sqrt(2) lfs.
    assert ratio.min() >= 0.5 * (1 - SLACK)
    assert ratio.max() <= SQRT2 * (1 + SLACK)
    names = [b["name"] for b in c["bounds"]]
    assert len(names) == 2 and all(b["holds"] for b in c["bounds"])
    lower = next(b for b in c["bounds"] if b["is_lower"])
    upper = next(b for b in c["bounds"] if not b["is_lower"])
    assert lower["worst_ratio"] == pytest.approx(ratio.min(), rel=1e-12)
    assert upper["worst_ratio"] == pytest.approx(ratio.max(), rel=1e-12)


def test_2d_arrays_are_the_command_lines_numbers(tmp_path, comb):
    plc, r = comb
    run_cli("estimate", COMB, "-o", tmp_path, "-q", "--no-svg", "--no-vtu")
    base = tmp_path / "comb"
    first = plc.first_id
    np.testing.assert_array_equal(table(f"{base}.1.node", [1, 2]), r.vertices)  # 17 digits: exact
    np.testing.assert_array_equal(table(f"{base}.1.ele", [1, 2, 3], int) - first, r.triangles)
    edges = table(f"{base}.1.edge", [1, 2, 3], int) - first
    np.testing.assert_array_equal(edges[:, :2], r.subsegments)
    np.testing.assert_array_equal(edges[:, 2], r.subsegment_segments)
    points = json.load(open(f"{base}.lfs.json"))["points"]
    np.testing.assert_array_equal([p["estimate"] for p in points], r.estimates)


def test_ruppert_on_non_acute_input(tmp_path):
    square = delfs.Plc2([[0, 0], [3, 0], [3, 1], [0, 1], [1, 0.5]], [[0, 1], [1, 2], [2, 3], [3, 0]])
    r = delfs.estimate(square, algorithm="ruppert")
    assert r.algorithm == "ruppert" and r.status == "complete"
    c = delfs.check(square, r)
    assert c["all_hold"]


def test_3d_result_arrays_and_the_theorem_bounds(three_squares):
    plc, r = three_squares
    n = len(plc.points)
    assert r.dimension == 3 and r.status == "complete"
    v = r.vertices
    assert v.shape[1] == 3
    np.testing.assert_array_equal(v[:n], plc.points)
    assert set(np.unique(r.kinds[n:])) <= {1, 2}
    assert [s[0] for s in r.steps] == ["0", "1a", "1b", "2a", "2b"]
    counts = [s[1] for s in r.steps]
    assert counts == sorted(counts) and counts[-1] == len(v)
    assert len(r.face_triangles) == len(r.face_triangle_faces) > 0
    assert set(r.face_triangle_faces) == set(range(len(plc.faces)))
    assert len(r.tetrahedra) > 0
    np.testing.assert_allclose(r.estimates, nearest_neighbour_distances(v, n), rtol=1e-15)
    np.testing.assert_allclose(r.estimates, np.linalg.norm(v[r.nearest] - v[:n], axis=1), rtol=1e-15)
    c = delfs.check(plc, r)
    assert c["dimension"] == 3 and c["all_hold"] and c["lower_holds"]
    length = np.linalg.norm(v[r.subsegments[:, 0]] - v[r.subsegments[:, 1]], axis=1)
    np.testing.assert_allclose(c["length"], length, rtol=1e-15)
    np.testing.assert_array_equal(c["segment"], r.subsegment_segments)
    # Theorems 4 and 5: min(fs_1/16, lfs/4) <= |s| <= min(sqrt(2) fs_1, 5/3 lfs).
    fs1, lfs = c["fs_1"], c["lfs"]
    assert (length >= np.minimum(fs1 / 16, lfs / 4) * (1 - SLACK)).all()
    assert (length <= SQRT2 * fs1 * (1 + SLACK)).all()
    assert (length <= 5 / 3 * lfs * (1 + SLACK)).all()
    assert [b["bound"] for b in c["bounds"]] == pytest.approx([1 / 16, 1 / 4, SQRT2, 5 / 3])


def test_3d_arrays_are_the_command_lines_numbers(tmp_path, three_squares):
    plc, r = three_squares
    run_cli("estimate", THREE_SQUARES, "-o", tmp_path, "-q", "--no-svg", "--no-vtu")
    base = tmp_path / "three-squares"
    first = plc.first_id
    np.testing.assert_array_equal(table(f"{base}.1.node", [1, 2, 3]), r.vertices)
    edges = table(f"{base}.1.edge", [1, 2, 3], int) - first
    np.testing.assert_array_equal(edges[:, :2], r.subsegments)
    np.testing.assert_array_equal(edges[:, 2], r.subsegment_segments)
    faces = table(f"{base}.1.face", [1, 2, 3, 4], int) - first
    np.testing.assert_array_equal(faces[:, :3], r.face_triangles)
    np.testing.assert_array_equal(faces[:, 3], r.face_triangle_faces)
    j = json.load(open(f"{base}.lfs.json"))
    assert [s["vertices"] for s in j["steps"]] == [s[1] for s in r.steps]


def same_files_as_the_cli(tmp_path, result, input_path, py_kwargs, cli_args):
    """result.write(...) and `delfs estimate ...` write the same files with the same bytes
    (NAME.lfs.json: the same JSON but for "options", the command line it records)."""
    py_dir, cli_dir = tmp_path / "py", tmp_path / "cli"
    written = result.write(py_dir, **py_kwargs)
    run_cli("estimate", input_path, "-o", cli_dir, "-q", *cli_args)
    names = sorted(pathlib.Path(p).name for p in written)
    assert names == sorted(p.name for p in cli_dir.iterdir())
    for name in names:
        a, b = (py_dir / name).read_bytes(), (cli_dir / name).read_bytes()
        if name.endswith(".lfs.json"):
            ja, jb = json.loads(a), json.loads(b)
            assert ja.pop("options").startswith("estimate ")
            jb.pop("options")
            assert ja == jb, name
        else:
            assert a == b, name
    return names


def test_write_writes_the_cli_files_2d(tmp_path, comb):
    _, r = comb
    names = same_files_as_the_cli(tmp_path, r, COMB, {"sizing": "tetgen"}, ["--sizing", "tetgen"])
    assert "comb.1.area" in names and "comb.svg" in names and "comb.vtu" in names


def test_write_writes_the_cli_files_3d(tmp_path, three_squares):
    _, r = three_squares
    names = same_files_as_the_cli(tmp_path, r, THREE_SQUARES, {"sizing": "gmsh", "tets": True},
                                  ["--sizing", "gmsh", "--tets"])
    assert "three-squares.geo" in names and "three-squares.face-1.step-2b.svg" in names


def test_the_json_written_by_write_is_read_back_by_delfs_report(tmp_path, three_squares):
    plc, r = three_squares
    r.write(tmp_path, svg=False, vtu=False)
    out = tmp_path / "report.json"
    run_cli("report", tmp_path / "three-squares.lfs.json", "--top", 5, "--json", out, "-q")
    cli_spots = json.load(open(out))["spots"]
    spots = delfs.report(plc, r, top=5)
    assert [s["sentence"] for s in spots] == [s["sentence"] for s in cli_spots]
    assert [s["estimate"] for s in spots] == [s["estimate"] for s in cli_spots]
    assert spots[0]["estimate"] == min(np.linalg.norm(
        r.vertices[r.subsegments[:, 0]] - r.vertices[r.subsegments[:, 1]], axis=1))


def test_report_2d_names_the_features(comb):
    plc, r = comb
    spots = delfs.report(plc, r, top=3)
    assert 1 <= len(spots) <= 3
    assert spots[0]["rank"] == 1 and spots[0]["measure"] == "lfs"
    assert spots[0]["estimate"] == r.estimates.min()
    assert {spots[0]["lfs"]["first"]["kind"], spots[0]["lfs"]["second"]["kind"]} <= {"point", "segment"}
    assert isinstance(spots[0]["sentence"], str) and "lfs" in spots[0]["sentence"]


def mesh_equal(a, b):
    np.testing.assert_array_equal(a.points, b.points)
    assert [c.type for c in a.cells] == [c.type for c in b.cells]
    for ca, cb in zip(a.cells, b.cells):
        np.testing.assert_array_equal(ca.data, cb.data)
    assert sorted(a.point_data) == sorted(b.point_data)
    for k in a.point_data:
        np.testing.assert_array_equal(a.point_data[k], b.point_data[k])
    assert sorted(a.cell_data) == sorted(b.cell_data)
    for k in a.cell_data:
        for x, y in zip(a.cell_data[k], b.cell_data[k]):
            np.testing.assert_array_equal(x, y)


@pytest.mark.parametrize("which", ["comb", "three_squares"])
def test_to_meshio_round_trips_through_vtu_and_matches_the_cli_vtu(tmp_path, which, request):
    plc, r = request.getfixturevalue(which)
    tets = which == "three_squares"
    m = r.to_meshio(tets=tets)
    assert isinstance(m, meshio.Mesh)
    assert m.points.shape == (len(r.vertices), 3)
    path = tmp_path / "mesh.vtu"
    m.write(path)
    mesh_equal(m, meshio.read(path))
    # The command line's NAME.vtu holds the same points, cells and data.
    r.write(tmp_path / "out", svg=False, tets=tets)
    stem = pathlib.Path(plc.source).stem
    mesh_equal(m, meshio.read(tmp_path / "out" / f"{stem}.vtu"))


def test_a_vertex_budget_gives_a_partial_result_not_an_exception(three_squares):
    plc, full = three_squares
    r = delfs.estimate(plc, max_vertices=len(plc.points) + 5)
    assert r.partial and r.status == "vertex-budget"
    assert f"vertex budget of {len(plc.points) + 5} reached" in r.stop_message
    assert r.stopped_in_step in ("0", "1a", "1b", "2a", "2b")
    assert len(r.vertices) < len(full.vertices)
    r2 = delfs.estimate(COMB, max_vertices=30)
    assert r2.partial and r2.status == "vertex-budget" and len(r2.vertices) <= 30
    assert r2.stopped_in_step == "refine"


def test_bad_options_are_usage_errors(comb):
    plc, _ = comb
    with pytest.raises(ValueError, match="algorithm"):
        delfs.estimate(plc, algorithm="delaunay")
    with pytest.raises(ValueError, match="gradation"):
        delfs.estimate(plc, gradation=0)
    with pytest.raises(TypeError, match="progress"):
        delfs.estimate(plc, progress=3)
    with pytest.raises(TypeError):
        delfs.estimate(42)
    other = delfs.Plc2([[0, 0], [1, 0]])
    with pytest.raises(ValueError, match="not computed from this PLC"):
        delfs.check(other, delfs.estimate(plc))


def test_progress_is_reported_during_a_long_run():
    calls = []
    r = delfs.estimate(fine_plc(), progress=lambda *a: calls.append(a))
    assert len(calls) >= 2
    for step, vertices, queued, seconds in calls:
        assert isinstance(step, str) and step
        assert isinstance(vertices, int) and isinstance(queued, int)
        assert seconds >= 0
    counts = [c[1] for c in calls]
    assert counts == sorted(counts) and counts[-1] <= len(r.vertices)


def test_an_exception_in_progress_is_raised_after_the_run():
    def stop(*_):
        raise RuntimeError("enough")
    with pytest.raises(RuntimeError, match="enough"):
        delfs.estimate(fine_plc(), progress=stop)


def test_the_gil_is_released_during_estimate():
    plc = fine_plc()
    r = other_threads_run_during(lambda progress: delfs.estimate(plc, progress=progress))
    assert r.status == "complete"


@pytest.mark.needs_data
def test_a_real_2d_file_matches_check(tmp_path):
    plc = delfs.read(DATA_DIR / "2d" / "la.poly")
    r = delfs.estimate(plc)
    c = delfs.check(plc, r)
    assert c["all_hold"]
    ratio = r.estimates / c["lfs"]
    assert 0.5 * (1 - SLACK) <= ratio.min() and ratio.max() <= SQRT2 * (1 + SLACK)
