# SPDX-License-Identifier: GPL-3.0-or-later
"""The step API: delfs.Refinement2d and delfs.Algorithm4 run a refinement one step at a
time (include/delfs/refinement_2d.h, algorithm4.h). Driving the steps gives the result
delfs.estimate gives; between steps the state is a Result; misuse has a defined outcome."""
import gc
import math
import threading

import numpy as np
import pytest

import delfs
from conftest import SOURCE_DIR, fine_plc, other_threads_run_during

COMB = SOURCE_DIR / "examples" / "2d" / "comb.poly"
THREE_SQUARES = SOURCE_DIR / "examples" / "3d" / "three-squares.poly"
SLACK = 1e-9  # delfs's kCheckSlack
SQRT2 = math.sqrt(2)


def same_result(a, b):
    assert (a.dimension, a.status, a.partial, a.algorithm) == (b.dimension, b.status, b.partial, b.algorithm)
    for name in ("vertices", "kinds", "features", "subsegments", "subsegment_segments", "triangles",
                 "face_triangles", "face_triangle_faces", "tetrahedra", "estimates", "nearest",
                 "spacing", "sizing"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    assert [s[:2] for s in a.steps] == [s[:2] for s in b.steps]


def test_refinement2d_runs_step_0_then_refine_and_gives_estimates_result():
    plc = delfs.read(COMB)
    run = delfs.Refinement2d(plc)
    assert delfs.Refinement2d.steps == ("0", "refine")
    assert (run.next_step, run.current_step, run.finished, run.status) == ("0", "", False, "complete")
    before = run.snapshot()
    assert len(before.vertices) == 0 and before.partial
    assert run.run_next_step()
    assert (run.next_step, run.current_step) == ("refine", "0")
    # After Step 0 the mesh is the Delaunay triangulation of the input points: N(q0) is the
    # distance to the nearest other input point.
    after0 = run.snapshot()
    p = plc.points
    d = np.sqrt(((p[:, None, :] - p[None, :, :]) ** 2).sum(axis=2))
    np.fill_diagonal(d, np.inf)
    np.testing.assert_array_equal(after0.vertices, p)
    np.testing.assert_allclose(after0.estimates, d.min(axis=1), rtol=1e-15)
    assert after0.partial and after0.status == "complete" and [s[0] for s in after0.steps] == ["0"]
    assert run.run_next_step()
    assert (run.next_step, run.current_step, run.finished) == ("", "refine", True)
    assert not run.run_next_step()
    done = run.snapshot()
    assert not done.partial
    result = run.finish()
    same_result(result, delfs.estimate(plc))
    same_result(done, result)


def test_algorithm4_runs_the_five_steps_and_gives_estimates_result():
    plc = delfs.read(THREE_SQUARES)
    run = delfs.Algorithm4(plc)
    assert delfs.Algorithm4.steps == ("0", "1a", "1b", "2a", "2b")
    seen, counts = [], []
    while run.next_step:
        step = run.next_step
        assert run.run_next_step()
        assert run.current_step == step
        seen.append(step)
        snap = run.snapshot()
        counts.append(len(snap.vertices))
        assert [s[0] for s in snap.steps] == seen
        assert len(snap.tetrahedra) == 0 and len(run.snapshot(tetrahedra=True).tetrahedra) > 0
        if step == "1b":
            # Lemmas 6 and 7, after Step 1b: fs_1(s)/4 <= |s| <= sqrt(2) fs_1(s).
            c = delfs.check(plc, snap)
            assert (c["length"] >= c["fs_1"] / 4 * (1 - SLACK)).all()
            assert (c["length"] <= SQRT2 * c["fs_1"] * (1 + SLACK)).all()
    assert seen == list(delfs.Algorithm4.steps) and counts == sorted(counts)
    assert run.finished and not run.run_next_step()
    result = run.finish()
    same_result(result, delfs.estimate(plc))


def test_finish_alone_equals_estimate_with_the_same_options():
    plc = delfs.read(THREE_SQUARES)
    same_result(delfs.Algorithm4(plc, step2a="halves").finish(), delfs.estimate(plc, step2a="halves"))
    comb = delfs.read(COMB)
    same_result(delfs.Refinement2d(comb, gradation=0.25).finish(), delfs.estimate(comb, gradation=0.25))


def test_after_finish_every_call_has_a_defined_outcome():
    run = delfs.Algorithm4(delfs.read(THREE_SQUARES))
    assert run.run_next_step()
    result = run.finish()
    assert result.status == "complete" and not result.partial
    assert run.finish() is result
    assert run.snapshot() is result and run.snapshot(tetrahedra=True) is result
    assert not run.run_next_step()
    assert (run.next_step, run.current_step, run.finished, run.status) == ("", "2b", True, "complete")
    assert "finished" in repr(run)


def test_a_budget_stops_a_step_and_ends_the_run():
    plc = fine_plc()
    run = delfs.Refinement2d(plc, max_vertices=len(plc.points) + 10)
    assert run.run_next_step() and run.run_next_step()
    assert run.finished and run.status == "vertex-budget" and run.next_step == ""
    r = run.finish()
    assert r.partial and r.status == "vertex-budget" and r.stopped_in_step == "refine"


def test_the_run_keeps_its_plc_alive():
    def make():
        square = [[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.01]]
        return delfs.Refinement2d(delfs.Plc2(square, [[0, 1], [1, 2], [2, 3], [3, 0]]))
    run = make()
    gc.collect()
    r = run.finish()
    assert r.status == "complete" and len(r.vertices) > 5
    assert len(run.plc.points) == 5


def test_start_errors_and_bad_options():
    acute = delfs.Plc2([[0, 0], [1, 0], [1, 0.1]], [[0, 1], [0, 2]])
    with pytest.raises(delfs.InputError) as caught:
        delfs.Refinement2d(acute, algorithm="ruppert")
    assert caught.value.kind == "acute-input-angle"
    assert delfs.Refinement2d(acute, algorithm="ruppert", force=True).finish().algorithm == "ruppert"
    with pytest.raises(ValueError, match="algorithm"):
        delfs.Refinement2d(acute, algorithm="delaunay")
    with pytest.raises(ValueError, match="max_vertices"):
        delfs.Refinement2d(acute, max_vertices=0)
    with pytest.raises(TypeError, match="progress"):
        delfs.Refinement2d(acute, progress=3)
    with pytest.raises(TypeError):
        delfs.Refinement2d(delfs.read(THREE_SQUARES))
    with pytest.raises(ValueError, match="step2a"):
        delfs.Algorithm4(delfs.read(THREE_SQUARES), step2a="thirds")
    with pytest.raises(TypeError):
        delfs.Algorithm4(acute)


def test_a_call_from_inside_a_step_is_refused():
    # The progress callback runs inside run_next_step (with the GIL): the object is busy,
    # as it is while another thread is inside one of its steps.
    refused = []

    def progress(*_):
        try:
            run.snapshot()
        except RuntimeError as e:
            refused.append(str(e))

    run = delfs.Refinement2d(fine_plc(), progress=progress)
    run.finish()
    assert refused and "another thread" in refused[0]


def test_a_step_releases_the_gil():
    holder = {}

    def run_refine(progress):
        run = delfs.Refinement2d(fine_plc(), progress=progress)
        run.run_next_step()
        holder["ran"] = run.run_next_step()
        return run

    run = other_threads_run_during(run_refine)
    assert holder["ran"] and run.status == "complete"


def test_two_step_runs_in_two_threads():
    runs = [delfs.Refinement2d(fine_plc()) for _ in range(2)]
    results = [None, None]

    def work(i):
        results[i] = runs[i].finish()

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    same_result(results[0], results[1])
    assert results[0].status == "complete"


def test_a_step_run_takes_estimates_options_and_its_result_writes_estimates_files(tmp_path):
    plc = delfs.read(THREE_SQUARES)
    options = {"step2a": "halves", "svg": False, "snapshots": True, "sizing": "gmsh", "gradation": 0.75}
    stepped, estimated = delfs.Algorithm4(plc, **options).finish(), delfs.estimate(plc, **options)
    same_result(stepped, estimated)
    assert stepped.options == estimated.options and stepped.gradation == 0.75
    a, b = stepped.write(tmp_path / "a"), estimated.write(tmp_path / "b")
    assert [p.replace("/a/", "/b/") for p in a] == b and any(".step-2b.node" in p for p in a)
    for x, y in zip(a, b):
        assert open(x, "rb").read().replace(b"/a ", b"/b ") == open(y, "rb").read(), x
    # What Algorithm 4 keeps follows from the outputs: without pictures and snapshots, no
    # per-step snapshots, so the result cannot write them.
    bare = delfs.Algorithm4(plc, svg=False).finish()
    with pytest.raises(ValueError, match="kept no per-step snapshots"):
        bare.write(tmp_path / "c", svg=True)
    assert len(bare.write(tmp_path / "c")) == len(delfs.estimate(plc, svg=False).write(tmp_path / "d"))
