# SPDX-License-Identifier: GPL-3.0-or-later
"""figures: delfs-bench's JSON read into a row's figures, and what is read from rows."""
import pytest

from delfsbench.figures import (complete, delfs_figures, floor_ratio, goals_input_2d, in_process_seconds,
                                label_of, memory_ratio, side, users_path_figures, users_peak_ratio,
                                users_steps_ratio, users_time_ratio)


def estimate_3d(seconds, step2b_seconds, inserted=True):
    """A `delfs-bench estimate` JSON of a 3D input, as bench/delfs_bench.cpp prints it."""
    steps = {"0": {"vertices": 8, "seconds": 0.01, "inserted": 0},
             "2a": {"vertices": 100, "seconds": 0.1, "inserted": 92},
             "2b": {"vertices": 400, "seconds": step2b_seconds, "inserted": 300}}
    if not inserted:  # an older binary
        for s in steps.values():
            del s["inserted"]
    return {"input": "x.poly", "dimension": 3, "algorithm": "4", "points": 8, "segments": 12, "faces": 6,
            "vertices": 400, "input_points": 8, "on_segments": 92, "on_faces": 300, "subsegments": 104,
            "status": "complete", "stopped_in_step": "", "seconds_read": 0.02, "seconds": seconds,
            "steps": steps, "closed": True, "peak_rss_kib": 5000}


def test_3d_figures_are_medians_of_the_runs():
    runs = [estimate_3d(1.0, 0.5), estimate_3d(3.0, 0.9), estimate_3d(2.0, 0.6)]
    fig = delfs_figures(runs, [100, 300, 200], 3)
    assert fig["seconds"] == 2.0
    assert fig["peak_kib"] == 200
    assert fig["runs"] == [1.0, 3.0, 2.0]
    assert fig["features"] == 8 + 12 + 6
    assert fig["steps"]["2b"] == 0.6
    assert fig["step2b_inserted"] == 300
    assert fig["step2b_rate"] == pytest.approx(300 / 0.6)
    assert fig["on_faces"] == 300 and fig["closed"] is True


def test_an_older_binary_s_step2b_inserted_is_the_vertex_difference():
    fig = delfs_figures([estimate_3d(1.0, 0.5, inserted=False)], [100], 3)
    assert fig["step2b_inserted"] == 400 - 100


def test_2d_figures_have_no_steps():
    run = {"dimension": 2, "points": 4, "segments": 4, "vertices": 50, "status": "complete",
           "seconds_read": 0.001, "seconds": 0.01, "steps": {"triangulate": 0.001, "refine": 0.009}}
    fig = delfs_figures([run], [1000], 2)
    assert fig["features"] == 8 and fig["faces"] == 0
    assert "steps" not in fig and "step2b_rate" not in fig


def test_users_path_figures_and_ratios(row):
    users = users_path_figures([2.0, 4.0, 3.0], [1000, 1400, 1200], [10, 10, 10], [0, 0, 0])
    assert users["seconds"] == 3.0 and users["peak_kib"] == 1200 and users["status"] == "complete"
    r = row("a", "cad", 100, seconds=2.0, seconds_read=0.5, peak_kib=1000, users_path=users)
    assert in_process_seconds(r) == 2.5
    assert users_time_ratio(r) == pytest.approx(3.0 / 2.5)
    assert users_peak_ratio(r) == pytest.approx(1.2)
    assert users_path_figures([1.0], [1], [0], [3])["status"] == "stopped"


def test_the_users_path_is_compared_with_the_whole_library_call_where_reported(row):
    users = users_path_figures([3.0], [1200], [10], [0])
    r = row("a", "cad", 100, seconds=2.0, seconds_read=0.5, seconds_execute=2.8, peak_kib=1000, users_path=users)
    assert in_process_seconds(r) == 2.8
    assert users_time_ratio(r) == pytest.approx(3.0 / 2.8)
    assert users_steps_ratio(r) == pytest.approx(3.0 / 2.5)
    figs = delfs_figures([{"points": 1, "segments": 1, "vertices": 9, "status": "complete", "seconds": s,
                           "seconds_read": 0.1, "seconds_execute": s + 0.2, "steps": {}} for s in (1.0, 3.0, 2.0)],
                         [10, 30, 20], 2)
    assert figs["seconds_execute"] == pytest.approx(2.2)
    assert figs["execute_runs"] == pytest.approx([1.2, 3.2, 2.2])


def test_the_time_ratio_is_the_median_of_the_paired_runs_ratios(row):
    # Each whole command's run beside the delfs-bench run before it: a slow moment (the
    # third pair) slows both, and the pairs say 1.1 where the medians say 3.3 / 4.0.
    users = users_path_figures([2.2, 3.3, 11.0], [1200] * 3, [10] * 3, [0] * 3)
    r = row("a", "cad", 100, seconds=2.0, seconds_execute=4.0, execute_runs=[2.0, 4.0, 10.0],
            users_path=users)
    assert users_time_ratio(r) == pytest.approx(1.1)
    r["execute_runs"] = [2.0, 4.0]  # a run missing: the ratio of the medians
    assert users_time_ratio(r) == pytest.approx(3.3 / 4.0)


def test_a_failed_or_missing_users_path_has_no_ratio(row):
    assert users_time_ratio(row("a", "cad", 100, 1.0)) is None
    failed = row("a", "cad", 100, 1.0, users_path={"error": "killed", "status": "killed"})
    assert users_time_ratio(failed) is None and users_peak_ratio(failed) is None


def test_sides_and_ratios(row):
    r = row("a", "wheels3d", 100, seconds=3.0, floor_seconds=1.5, peak_kib=3000, floor_peak_kib=2000,
            before={"seconds": 6.0, "floor_seconds": 1.5, "status": "complete"})
    assert side(r, "after") is r
    assert floor_ratio(side(r, "before")) == 4.0
    assert floor_ratio(r) == 2.0 and memory_ratio(r) == 1.5
    r["before"] = {"error": "failed", "status": "failed"}
    assert side(r, "before") is None and floor_ratio(None) is None


def test_labels_say_a_stopped_run(row):
    assert label_of(row("a", "cad", 1, 1.0)) == "a"
    assert label_of(row("a", "cad", 1, 1.0, status="time-budget")) == "a (time-budget)"
    assert complete(row("a", "cad", 1, 1.0)) and not complete(None)


def test_the_2d_goals_input_is_named_else_the_largest(row):
    a = row("segments2d-1100", "segments2d", 10, 1.0)
    b = row("segments2d-400000", "segments2d", 1000, 1.0)
    c = row("segments2d-10000", "segments2d", 100, 1.0)
    big = row("segments2d-1063000", "segments2d", 10 ** 7, 1.0, scaling_only=True)
    pairs = [(r, r) for r in (a, b, c, big)]
    assert goals_input_2d(pairs, "segments2d-400000")[0] is b
    assert goals_input_2d([(r, r) for r in (a, c, big)], "segments2d-400000")[0] is c
    assert goals_input_2d([], "segments2d-400000") is None
