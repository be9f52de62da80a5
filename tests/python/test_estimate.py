# SPDX-License-Identifier: GPL-3.0-or-later
"""delfs.estimate from Python: the arrays against the theorem bounds, delfs.check and the
command line's files (identical numbers for the same input and options); write() against
the command line's files; to_meshio() through a .vtu file; budgets; progress; the GIL; the
keywords, which are the run plan's options table (delfs.plan_options(), as the command
line's options)."""
import inspect
import json
import math
import pathlib
import re
import shlex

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
    for by in ("lfs", "estimate"):
        out = tmp_path / f"report-{by}.json"
        run_cli("report", tmp_path / "three-squares.lfs.json", "--top", 5, "--by", by, "--json", out, "-q")
        cli_spots = json.load(open(out))["spots"]
        # One shape: Python's records are NAME.report.json's, field for field.
        assert delfs.report(plc, r, top=5, by=by) == cli_spots
    spots = delfs.report(plc, r, top=5, by="estimate")
    assert min(s["estimate"] for s in spots) == min(np.linalg.norm(
        r.vertices[r.subsegments[:, 0]] - r.vertices[r.subsegments[:, 1]], axis=1))
    with pytest.raises(ValueError, match="by must be one of lfs, estimate"):
        delfs.report(plc, r, by="size")


def array_plc(dimension):
    """A PLC built from arrays: 2D a 10 x 2 plate with a slot 0.1 wide inside (a second
    loop); 3D a unit cube with a free segment inside."""
    if dimension == 2:
        return delfs.Plc2([[0, 0], [10, 0], [10, 2], [0, 2], [3, 0.95], [6, 0.95], [6, 1.05], [3, 1.05]],
                          [[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4]])
    cube = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], dtype=float)
    quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]
    points = np.vstack([cube, [[0.25, 0.25, 0.5], [0.75, 0.75, 0.5]]])
    return delfs.Plc3(points, quads, segments=[[8, 9]])


@pytest.mark.parametrize("dimension", [2, 3])
def test_write_saves_an_array_plc_beside_its_results_for_delfs_report(tmp_path, dimension):
    plc = array_plc(dimension)
    r = delfs.estimate(plc)
    paths = r.write(tmp_path, name="part", svg=False, vtu=False)
    saved = tmp_path / "part.poly"
    assert str(saved) in paths and saved.is_file()
    record = json.load(open(tmp_path / "part.lfs.json"))
    assert record["input"] == str(saved)
    # The recorded command line is one that runs, on the saved file, and gives this result.
    words = shlex.split(record["options"])
    assert words[:4] == ["estimate", str(saved), "-o", str(tmp_path)]
    again = tmp_path / "again"
    run_cli(*words[:3], again, *words[4:], "--no-svg", "--no-vtu", "-q")
    key = "points" if dimension == 2 else "subsegments"
    assert json.load(open(again / "part.lfs.json"))[key] == record[key]
    # delfs report reads it back, and gives Python's records.
    out = tmp_path / "report.json"
    p = run_cli("report", tmp_path / "part.lfs.json", "--json", out, "-q", check=False)
    assert p.returncode == 0 and p.stderr == "", p.stderr
    assert json.load(open(out))["spots"] == delfs.report(plc, r)
    # Writing again is the same file; another PLC under the name is refused, the file kept.
    assert str(saved) in r.write(tmp_path, name="part", svg=False, vtu=False)
    text = saved.read_text()
    other = delfs.estimate(delfs.Plc2([[0, 0], [1, 0], [1, 1]], [[0, 1], [1, 2], [2, 0]]))
    with pytest.raises(FileExistsError, match="part.poly exists and is not this PLC"):
        other.write(tmp_path, name="part", svg=False, vtu=False)
    assert saved.read_text() == text


def test_report_says_when_the_input_it_names_is_gone(tmp_path):
    r = delfs.estimate(array_plc(2))
    r.write(tmp_path, name="part", svg=False, vtu=False)
    (tmp_path / "part.poly").unlink()
    p = run_cli("report", tmp_path / "part.lfs.json", check=False)
    assert p.returncode != 0
    assert re.search(r"part\.lfs\.json: names its input .*part\.poly, which is not a file here nor "
                     r"beside the result", p.stderr), p.stderr
    assert len(p.stderr.strip().splitlines()) == 1


def test_report_2d_names_the_features(comb):
    plc, r = comb
    spots = delfs.report(plc, r, top=3)
    assert 1 <= len(spots) <= 3
    assert spots[0]["rank"] == 1 and spots[0]["measure"] == "lfs"
    # Ranked by lfs: the width is lfs, a number, as in the JSON; the pair lifted to segments.
    assert spots[0]["width"] == spots[0]["lfs"] == min(s["lfs"] for s in spots)
    assert {spots[0]["first"]["kind"], spots[0]["second"]["kind"]} <= {"point", "segment"}
    assert {b["kind"] for b in spots[0]["between"]} <= {"point", "segment"}
    assert isinstance(spots[0]["sentence"], str) and "width" in spots[0]["sentence"]
    by_estimate = delfs.report(plc, r, top=3, by="estimate")
    assert by_estimate[0]["estimate"] == r.estimates.min()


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


# --- The keywords are the run plan's options (python/options.h) ---

OPTIONS = {o["name"]: o for o in delfs.plan_options()}

# A cube as OFF: twelve triangles, merged into six squares by merge_coplanar.
CUBE_POINTS = [[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)]
CUBE_TRIANGLES = [[0, 1, 3], [0, 3, 2], [4, 5, 7], [4, 7, 6], [0, 1, 5], [0, 5, 4],
                  [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 3, 7], [1, 7, 5]]


def write_cube_off(path):
    lines = ["OFF", f"{len(CUBE_POINTS)} {len(CUBE_TRIANGLES)} 0"]
    lines += [" ".join(str(c) for c in p) for p in CUBE_POINTS]
    lines += ["3 " + " ".join(str(i) for i in t) for t in CUBE_TRIANGLES]
    path.write_text("\n".join(lines) + "\n")
    return path


def cli_option_names():
    """The plan options `delfs estimate --help` lists (--no-svg is svg's)."""
    flags = re.findall(r"^\s+(?:-\w,)?--([a-z0-9-]+)", run_cli("estimate", "--help").stdout, re.M)
    names = {f.removeprefix("no-").replace("-", "_") for f in flags}
    return names - {"help", "output", "quiet"}


def test_the_keywords_are_the_command_lines_options():
    assert set(OPTIONS) == cli_option_names()
    for o in OPTIONS.values():
        assert o["group"] in ("read", "refine", "output") and o["dimension"] in (0, 2, 3)
        assert o["help"]


def test_the_docstrings_list_every_option_with_its_default_and_help():
    doc = delfs.estimate.__doc__
    params = inspect.signature(delfs.estimate).parameters
    assert list(params)[:2] == ["plc_or_path", "progress"]
    for name, o in OPTIONS.items():
        assert f"  {name}={o['default']!r}\n      {o['help']}\n" in doc, name
        assert params[name].default == o["default"] and params[name].kind == inspect.Parameter.KEYWORD_ONLY
    outputs = {n for n, o in OPTIONS.items() if o["group"] == "output"}
    assert set(inspect.signature(delfs.Result.write).parameters) == {"self", "folder", "name"} | outputs
    reading = {n for n, o in OPTIONS.items() if o["group"] == "read"}
    assert set(inspect.signature(delfs.read).parameters) == {"path"} | reading
    for cls, dim in ((delfs.Refinement2d, 2), (delfs.Algorithm4, 3)):
        takes = {n for n, o in OPTIONS.items() if o["group"] != "read" and o["dimension"] in (0, dim)}
        assert set(inspect.signature(cls).parameters) == {"plc", "progress"} | takes
    for name in outputs:
        assert f"  {name}={OPTIONS[name]['default']!r}\n" in delfs.Result.write.__doc__


def test_an_unknown_keyword_is_a_type_error_naming_it_and_the_options(comb):
    plc, r = comb
    with pytest.raises(TypeError, match="unexpected keyword argument 'max_vertex'") as caught:
        delfs.estimate(plc, max_vertex=10)
    assert ", ".join(OPTIONS) in str(caught.value)
    with pytest.raises(TypeError, match=r"Result.write\(\) takes no option 'algorithm' \(how the "
                                        r"refinement runs: an option of delfs.estimate\); its options are svg, "):
        r.write("unused", algorithm="ruppert")
    with pytest.raises(TypeError, match=r"read\(\) takes no option 'svg'"):
        delfs.read(COMB, svg=False)
    with pytest.raises(TypeError, match=r"Refinement2d\(\) takes no option 'step2a' \(3D input only\)"):
        delfs.Refinement2d(plc, step2a="halves")


@pytest.mark.parametrize("keyword,value,wanted", [
    ("max_vertices", "100", "an int"), ("max_vertices", 1.5, "an int"), ("svg", 1, "True or False"),
    ("time_limit", "1", "a number"), ("gradation", True, "a number"), ("algorithm", 3, "a str"),
    ("sizing", False, "a str"),
])
def test_a_value_of_the_wrong_type_is_a_type_error(comb, keyword, value, wanted):
    with pytest.raises(TypeError, match=f"^{keyword} takes {wanted}.*, not {type(value).__name__}$"):
        delfs.estimate(comb[0], **{keyword: value})


def test_numpy_scalars_and_none_are_values_of_their_kind(comb):
    plc, full = comb
    r = delfs.estimate(plc, max_vertices=np.int64(10_000), gradation=np.float32(0.25), svg=np.bool_(False),
                       sizing=None)
    assert r.options["max_vertices"] == 10_000 and r.options["gradation"] == 0.25
    assert r.options["svg"] is False and r.options["sizing"] is None
    np.testing.assert_array_equal(r.estimates, full.estimates)


@pytest.mark.parametrize("keyword,value,sentence", [
    ("max_vertices", 0, "max_vertices must be positive, not '0'."),
    ("max_vertices", -3, "max_vertices must be positive, not '-3'."),
    ("time_limit", -1.0, "time_limit must be 0 or more, not '-1.0'."),
    ("gradation", math.inf, "gradation takes a number, not 'inf'."),
    ("algorithm", "delaunay", "algorithm must be one of lfs, ruppert, not 'delaunay'."),
    ("sizing", "netgen", "sizing must be one of tetgen, triangle, gmsh, not 'netgen'."),
])
def test_a_bad_value_is_a_value_error_with_the_librarys_sentence(comb, keyword, value, sentence):
    with pytest.raises(ValueError) as caught:
        delfs.estimate(comb[0], **{keyword: value})
    assert str(caught.value) == sentence


def test_an_option_of_the_other_dimension_is_refused_unless_at_its_default(comb, three_squares):
    with pytest.raises(ValueError, match="^algorithm applies to 2D input only; this input is 3D$"):
        delfs.estimate(three_squares[0], algorithm="ruppert")
    with pytest.raises(ValueError, match="^step2a applies to 3D input only; this input is 2D$"):
        delfs.estimate(str(COMB), step2a="halves")  # a path: its dimension is read first
    with pytest.raises(ValueError, match="^tets applies to 3D input only"):
        comb[1].write("unused", tets=True)
    # At their defaults they are accepted, so that one set of options serves both.
    both = {"algorithm": "lfs", "step2a": "fourths", "tets": False}
    assert delfs.estimate(comb[0], **both).status == delfs.estimate(THREE_SQUARES, **both).status == "complete"


def test_a_plc_read_already_keeps_its_reading_options(tmp_path):
    off = write_cube_off(tmp_path / "cube.off")
    plc = delfs.read(off, merge_coplanar=True)
    assert len(plc.faces) == 6
    with pytest.raises(ValueError, match="^merge_coplanar says how a file is read, but this PLC was read "
                                         "from .*cube.off already: pass merge_coplanar to delfs.read"):
        delfs.estimate(plc, merge_coplanar=False)
    r = delfs.estimate(plc, merge_coplanar=True)
    assert r.options["merge_coplanar"] and r.plc.faces == plc.faces
    r.write(tmp_path / "out", svg=False, vtu=False)
    j = json.load(open(tmp_path / "out" / "cube.lfs.json"))
    assert j["read"]["merge_coplanar"] and "--merge-coplanar" in j["options"]
    with pytest.raises(ValueError, match="this PLC was built from arrays"):
        delfs.estimate(delfs.Plc3(CUBE_POINTS, CUBE_TRIANGLES), strict=True)


def test_write_writes_the_estimates_outputs_unless_told_otherwise(tmp_path):
    r = delfs.estimate(COMB, svg=False, sizing="gmsh", gradation=0.25)
    names = {pathlib.Path(p).name for p in r.write(tmp_path / "a")}
    assert "comb.geo" in names and "comb.svg" not in names
    names = {pathlib.Path(p).name for p in r.write(tmp_path / "b", svg=True, sizing=None)}
    assert "comb.svg" in names and "comb.geo" not in names
    assert r.options["sizing"] == "gmsh"  # write's options are its own
    assert json.load(open(tmp_path / "b" / "comb.lfs.json"))["options"].endswith(" --gradation 0.25")


def test_a_results_options_run_it_again(comb, three_squares):
    for plc, r in (comb, three_squares):
        again = delfs.estimate(plc, **dict(r.options, max_vertices=10**6))
        np.testing.assert_array_equal(again.estimates, r.estimates)
        assert again.options == dict(r.options, max_vertices=10**6)


def same_run_as_the_cli(tmp_path, input_path, options, cli_args):
    """delfs.estimate(input_path, **options).write(DIR) and `delfs estimate input_path -o DIR
    cli_args` write the same files, byte for byte but for the command line NAME.lfs.json
    records ("options": the CLI records its own argv); and that recorded command line, run,
    writes the same files again."""
    py_dir, cli_dir, again_dir = tmp_path / "py", tmp_path / "cli", tmp_path / "again"
    r = delfs.estimate(str(input_path), **options)
    written = r.write(py_dir)
    cli = run_cli("estimate", input_path, "-o", cli_dir, "-q", *cli_args, check=False)
    assert cli.returncode == (0 if not r.partial else 3), cli.stderr
    names = sorted(pathlib.Path(p).name for p in written)
    assert names == sorted(p.name for p in cli_dir.iterdir())
    stem = pathlib.Path(input_path).stem
    recorded = json.loads((py_dir / f"{stem}.lfs.json").read_bytes())["options"]
    words = shlex.split(recorded)
    assert words[:4] == ["estimate", str(input_path), "-o", str(py_dir)]
    run_cli(*words[:3], again_dir, "-q", *words[4:], check=False)
    for name in names:
        a, b, c = (py_dir / name).read_bytes(), (cli_dir / name).read_bytes(), (again_dir / name).read_bytes()
        if name.endswith(".lfs.json"):
            ja, jb, jc = json.loads(a), json.loads(b), json.loads(c)
            # The run plan's record: the same, and the Result's options (sizing None is "").
            assert ja["plan"] == jb["plan"] == jc["plan"]
            assert ja["plan"] == {k: "" if v is None else v for k, v in r.options.items()}
            for j in (ja, jb, jc):
                j.pop("options")
            assert ja == jb == jc, name
            a, b = (x.replace(json.dumps(y["options"]).encode(), b'""')
                    for x, y in ((a, json.loads(a)), (b, json.loads(b))))
        assert a == b, name
    return r, names


def test_estimate_of_a_path_writes_the_cli_files_2d(tmp_path):
    r, names = same_run_as_the_cli(
        tmp_path, COMB,
        {"gradation": 0.3, "sizing": "gmsh", "svg": False, "time_limit": 1000.0, "strict": True,
         "max_records": 1000, "vtu_format": "ascii"},
        ["--max-records", "1000", "--strict", "--time-limit", "1000", "--gradation", "0.3",
         "--sizing", "gmsh", "--no-svg", "--vtu-format", "ascii"])
    assert "comb.geo" in names and "comb.svg" not in names and r.status == "complete"


def test_estimate_of_a_path_writes_the_cli_files_3d(tmp_path):
    r, names = same_run_as_the_cli(
        tmp_path, THREE_SQUARES,
        {"step2a": "halves", "tets": True, "sizing": "tetgen", "snapshots": True, "picture_faces": 2,
         "gradation": 0.7, "planarity_tolerance": 1e-6, "picture_vertices": 100},
        ["--picture-faces", "2", "--snapshots", "--step2a", "halves", "--tets", "--sizing", "tetgen",
         "--gradation", "0.7", "--planarity-tolerance", "1e-6", "--picture-vertices", "100"])
    assert "three-squares.tetgen.b.mtr" in names and "three-squares.step-2b.node" in names
    assert not any(".face-" in n for n in names)  # 3 faces > picture_faces
    assert "three-squares.overview.svg" not in names and len(r.vertices) > 100


def test_estimate_of_a_path_writes_the_cli_files_off_merged_and_partial(tmp_path):
    off = write_cube_off(tmp_path / "cube.off")
    r, names = same_run_as_the_cli(
        tmp_path, off, {"merge_coplanar": True, "weld_tolerance": 1e-9, "max_vertices": 30, "vtu": False},
        ["--merge-coplanar", "--weld-tolerance", "1e-9", "--max-vertices", "30", "--no-vtu"])
    assert r.partial and r.status == "vertex-budget" and len(r.plc.faces) == 6
    assert "cube.vtu" not in names and "cube.face-5.step-0.svg" in names


def test_strict_refuses_sizing_files_for_an_open_surface(tmp_path):
    open_box = SOURCE_DIR / "tests" / "data" / "bad" / "open-box.off"
    with pytest.raises(delfs.InputError) as caught:
        delfs.estimate(str(open_box), strict=True, sizing="tetgen")
    assert caught.value.kind == "open-surface"
    assert "the surface does not close a volume: 4 of its 12 edges" in str(caught.value)
    # Without sizing files it runs, with the warning; asking for them at write() is refused.
    r = delfs.estimate(str(open_box), strict=True)
    assert any("does not close a volume" in w for w in r.plc.warnings)
    with pytest.raises(delfs.InputError) as at_write:
        r.write(str(tmp_path), sizing="gmsh")
    assert at_write.value.kind == "open-surface"
    assert list(tmp_path.iterdir()) == []
