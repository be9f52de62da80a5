# SPDX-License-Identifier: GPL-3.0-or-later
"""Result.sizing_at: h anywhere (delfs::SizingField). Exactly Result.sizing at the result's
vertices (2D and 3D); the linear interpolation inside the result's triangles; the knobs
(hmin/hmax bound it, size_scale scales it); bad points and knobs are ValueError with
delfs.estimate's sentences; threads calling it at once get one thread's values."""
import concurrent.futures
import math

import numpy as np
import pytest

import delfs
from conftest import SOURCE_DIR

COMB = SOURCE_DIR / "examples" / "2d" / "comb.poly"
PYRAMID = SOURCE_DIR / "examples" / "3d" / "pyramid.poly"


@pytest.fixture(scope="module")
def comb():
    return delfs.estimate(COMB)


@pytest.fixture(scope="module")
def pyramid():
    return delfs.estimate(PYRAMID)


def test_exactly_the_written_sizing_at_the_vertices_2d(comb, tmp_path):
    h = comb.sizing_at(comb.vertices)
    assert h.shape == (len(comb.vertices),) and h.dtype == np.float64
    assert np.array_equal(h, comb.sizing)
    # With z (ignored), and from a list.
    assert np.array_equal(comb.sizing_at(np.c_[comb.vertices, np.full(len(h), 7.0)]), comb.sizing)
    assert comb.sizing_at(comb.vertices[:2].tolist()).tolist() == comb.sizing[:2].tolist()
    # What the files hold: NAME.vtu's "sizing" through meshio.
    assert np.array_equal(comb.to_meshio().point_data["sizing"], comb.sizing)


def test_exactly_the_written_sizing_at_the_vertices_3d(pyramid):
    assert np.array_equal(pyramid.sizing_at(pyramid.vertices), pyramid.sizing)
    # The run's own knobs, given explicitly, are the same field.
    o = pyramid.options
    same = pyramid.sizing_at(pyramid.vertices, size_scale=o["size_scale"], hmin=o["hmin"], hmax=o["hmax"],
                             gradation=o["gradation"])
    assert np.array_equal(same, pyramid.sizing)


def test_a_run_with_other_knobs_is_exact_at_its_vertices():
    r = delfs.estimate(COMB, size_scale=0.8, hmin=0.05, gradation=0.3)
    assert np.array_equal(r.sizing_at(r.vertices), r.sizing)
    assert r.sizing.min() >= 0.05
    # Its defaults are the run's: the library's defaults give other values.
    other = r.sizing_at(r.vertices, size_scale=0.5, hmin=0, gradation=0.5)
    assert not np.array_equal(other, r.sizing)
    assert np.array_equal(other, delfs.estimate(COMB).sizing)


def barycentric_reference(r, points):
    """h by the result's own triangles, numpy only: the triangle holding each point (the
    first found) and its barycentric weights; NaN for points outside every triangle."""
    v, t, h = r.vertices, r.triangles, r.sizing
    a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    area = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    out = np.full(len(points), np.nan)
    for i, x in enumerate(points):
        wa = ((b[:, 0] - x[0]) * (c[:, 1] - x[1]) - (b[:, 1] - x[1]) * (c[:, 0] - x[0])) / area
        wb = ((c[:, 0] - x[0]) * (a[:, 1] - x[1]) - (c[:, 1] - x[1]) * (a[:, 0] - x[0])) / area
        wc = 1 - wa - wb
        inside = np.flatnonzero((wa > 1e-9) & (wb > 1e-9) & (wc > 1e-9))
        if len(inside):
            k = inside[0]
            out[i] = wa[k] * h[t[k, 0]] + wb[k] * h[t[k, 1]] + wc[k] * h[t[k, 2]]
    return out


def test_interpolated_inside_the_triangles(comb):
    rng = np.random.default_rng(3)
    t = comb.triangles
    w = rng.exponential(size=(300, 3))
    w /= w.sum(axis=1, keepdims=True)
    points = np.einsum("ij,ijk->ik", w, comb.vertices[t[rng.integers(len(t), size=300)]])
    got = comb.sizing_at(points)
    want = barycentric_reference(comb, points)
    checked = ~np.isnan(want)
    assert checked.sum() > 250
    np.testing.assert_allclose(got[checked], want[checked], rtol=1e-9)
    # Between the corners' values, and never below the smallest h.
    assert got.min() >= comb.sizing.min()


def test_outside_the_gradation_rule(comb):
    v, h, g = comb.vertices, comb.sizing, comb.gradation
    lo, hi = v.min(axis=0), v.max(axis=0)
    points = np.array([lo - [1, 1], hi + [2, 0.5], [lo[0] - 3, hi[1]], [100.0, -50.0]])
    want = [min(h + g * np.linalg.norm(v - x, axis=1)) for x in points]
    np.testing.assert_allclose(comb.sizing_at(points), want, rtol=1e-12)


def test_nan_and_empty(pyramid):
    h = pyramid.sizing_at([[math.nan, 0, 0], [0, math.inf, 0], [0, 0, 0]])
    assert math.isnan(h[0]) and math.isnan(h[1]) and math.isfinite(h[2])
    assert pyramid.sizing_at(np.zeros((0, 3))).shape == (0,)


def test_knobs_bound_and_scale(comb):
    rng = np.random.default_rng(5)
    lo, hi = comb.vertices.min(axis=0), comb.vertices.max(axis=0)
    points = lo + rng.random((400, 2)) * (hi - lo)
    base = comb.sizing_at(points)
    m = float(np.median(comb.sizing))
    clamped = comb.sizing_at(points, hmin=0.5 * m, hmax=1.5 * m)
    # Inside the hull h is a convex combination of vertex values, all within [hmin, hmax].
    assert clamped.min() >= 0.5 * m * (1 - 1e-12)
    assert clamped.max() <= 1.5 * m * (1 + 1e-12)
    assert (clamped > base).any() and (clamped < base).any()
    # A larger scale never lowers h, and doubling it at most doubles it.
    double = comb.sizing_at(points, size_scale=2 * comb.options["size_scale"])
    assert (double >= base * (1 - 1e-12)).all() and (double <= 2 * base * (1 + 1e-12)).all()
    assert (double > base).any()
    # A knob set asked again gives the same values (the field kept on the Result).
    assert np.array_equal(comb.sizing_at(points, hmin=0.5 * m, hmax=1.5 * m), clamped)


def test_bad_points_and_knobs(comb, pyramid):
    with pytest.raises(ValueError, match=r"shape \(3, 4\)"):
        comb.sizing_at(np.zeros((3, 4)))
    with pytest.raises(ValueError, match=r"shape \(3,\)"):
        comb.sizing_at(np.zeros(3))
    with pytest.raises(ValueError, match=r"\(n, 3\) array of numbers for a 3D result, not an array of shape \(2, 2\)"):
        pyramid.sizing_at(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="array of numbers"):
        comb.sizing_at("points")
    # The knobs' sentences are delfs.estimate's.
    for knobs in [dict(hmin=-1), dict(size_scale=0), dict(gradation=-0.5), dict(hmin=2, hmax=1)]:
        with pytest.raises(ValueError) as estimate_error:
            delfs.estimate(COMB, **knobs)
        with pytest.raises(ValueError) as sizing_error:
            comb.sizing_at(comb.vertices, **knobs)
        sentence = str(sizing_error.value)
        assert str(estimate_error.value) in (sentence, f"{COMB}: {sentence}"), knobs
    with pytest.raises(TypeError, match="unexpected keyword argument 'tets'"):
        comb.sizing_at(comb.vertices, tets=True)


def test_threads_get_one_threads_values(pyramid):
    rng = np.random.default_rng(9)
    lo, hi = pyramid.vertices.min(axis=0), pyramid.vertices.max(axis=0)
    points = lo - 0.1 + rng.random((4000, 3)) * (hi - lo + 0.2)
    # A fresh result: the threads race the field's first build and its lazy location.
    r = delfs.estimate(PYRAMID)
    knobs = [dict(), dict(hmin=0.02), dict(), dict(hmin=0.02), dict(size_scale=1.0), dict()]
    with concurrent.futures.ThreadPoolExecutor(max_workers=6) as pool:
        results = list(pool.map(lambda k: r.sizing_at(points, **k), knobs))
    alone = {repr(k): delfs.estimate(PYRAMID).sizing_at(points, **k) for k in knobs}
    for k, got in zip(knobs, results):
        assert np.array_equal(got, alone[repr(k)], equal_nan=True), k


def test_the_gil_is_released(pyramid):
    """A Python thread runs while another one is inside a long sizing_at call."""
    import threading
    import time
    # Points inside the hull (random convex combinations of vertices): a few microseconds each.
    rng = np.random.default_rng(1)
    w = rng.exponential(size=(400000, 4))
    w /= w.sum(axis=1, keepdims=True)
    points = np.einsum("ij,ijk->ik", w, pyramid.vertices[rng.integers(len(pyramid.vertices), size=(400000, 4))])
    ticks = []
    done = threading.Event()

    def ticker():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    pyramid.sizing_at(points[:10])  # the field built before the long call
    helper = threading.Thread(target=ticker)
    helper.start()
    time.sleep(0.01)
    try:
        start = time.perf_counter()
        pyramid.sizing_at(points)
        end = time.perf_counter()
    finally:
        done.set()
        helper.join()
    # The other thread ticks about every millisecond when it can run; with the GIL held it
    # gets at most a tick or two at the call's ends. (Checked by building the module
    # without the gil_scoped_release: 1 tick in 77 ms against some 70 with it.)
    assert end - start > 0.05, "the call was too short to see another thread"
    assert sum(start < t < end for t in ticks) >= 10, "no other thread ran during the call: the GIL was held"
