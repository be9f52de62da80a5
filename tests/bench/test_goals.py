# SPDX-License-Identifier: GPL-3.0-or-later
"""goals: the goal figures from rows, their verdicts, and the Goals table."""
import pytest

from delfsbench.goals import goal_figures, goals_table, users_goal_figures, verdict


def users(seconds, peak_kib, status="complete"):
    return {"seconds": seconds, "peak_kib": peak_kib, "bytes": 1000, "runs": [seconds], "status": status}


@pytest.fixture
def rows(row):
    return [
        row("segments2d-1100", "segments2d", 10_000, seconds=0.1, floor_seconds=0.05),
        row("segments2d-400000", "segments2d", 4_000_000, seconds=40.0, floor_seconds=8.0, peak_kib=3000,
            floor_peak_kib=2000, users_path=users(44.0, 3300)),
        row("wheels3d-1", "wheels3d", 10_000, seconds=1.0, floor_seconds=0.5, step2b_rate=1000.0),
        row("wheels3d-4", "wheels3d", 40_000, seconds=4.0, floor_seconds=2.0, step2b_rate=1200.0),
        row("triangles3d-125", "triangles3d", 20_000, seconds=8.0, floor_seconds=2.0, step2b_rate=300.0),
        row("joint.off", "cad", 50_000, seconds=10.0, seconds_read=1.0, floor_seconds=5.0, peak_kib=1000,
            users_path=users(12.1, 1100)),
    ]


def test_floor_goals_pick_the_2d_goals_input_and_the_worst_3d(rows):
    g = goal_figures(rows, "after")
    assert g["floor2d"][0] == pytest.approx(5.0)
    assert g["floor2d"][1] == "segments2d-400000, 4,000,000 vertices"
    assert g["floor3d"][0] == pytest.approx(4.0)
    assert g["floor3d"][1] == "worst: triangles3d-125, 20,000 vertices, of 4 runs"
    assert g["floor3d"][2] is True
    assert g["mem2d"][0] == pytest.approx(1.5)


def test_exponent_goal_uses_10k_vertices_and_more(rows):
    g = goal_figures(rows, "after")
    assert g["exp_wheels3d"][0] == pytest.approx(1.0)
    assert g["exp_wheels3d"][1] == "2 inputs, 10,000 to 40,000 vertices"
    assert "exp_triangles3d" not in g  # one input only


def test_rate_goal_is_the_lowest_over_the_median(rows):
    value, detail = goal_figures(rows, "after")["rate"]
    assert value == pytest.approx(300.0 / 1000.0)
    assert detail.startswith("lowest: triangles3d-125, 300 vertices/s; median 1,000, of 3 inputs")


def test_a_run_stopped_by_the_clock_counts_against_the_3d_goal(rows, row):
    rows.append(row("anchor.off", "cad", 10, seconds=400.0, status="time-budget"))
    figure = goal_figures(rows, "after")["floor3d"]
    assert figure[2] is False
    assert "did not finish: anchor.off" in figure[1]
    assert verdict(figure, 3.0, False, 2.0) == "no (a run did not finish)"


def test_a_run_stopped_by_the_vertex_budget_counts_with_its_ratio(rows, row):
    rows.append(row("step.off", "cad", 5_000_000, seconds=50.0, floor_seconds=5.0, status="vertex-budget"))
    value, detail, finished = goal_figures(rows, "after")["floor3d"]
    assert value == pytest.approx(10.0) and finished
    assert "step.off stopped at the vertex budget" in detail


def test_verdicts_with_and_without_our_goal():
    assert verdict((1.8, "d"), 2.0, False, 1.5) == "yes (our goal: no)"
    assert verdict((1.4, "d"), 2.0, False, 1.5) == "yes (our goal: yes)"
    assert verdict((2.1, "d", True), 2.0, False, None) == "no"
    assert verdict((0.5, "d"), 1 / 3, True, None) == "yes"


def test_users_goals_are_the_worst_of_the_cad_parts_and_the_2d_goals_input(rows):
    g = users_goal_figures(rows, "after")
    # joint.off: 12.1 / (1 + 10) = 1.1; segments2d-400000: 44 / 40 = 1.1 in time, 1.1 and 1.1 in memory.
    assert g["users_time"][0] == pytest.approx(1.1)
    assert g["users_peak"][0] == pytest.approx(1.1)
    assert g["users_time"][1] == "worst: segments2d-400000, of 2 inputs: the CAD parts and segments2d-400000"
    assert verdict(g["users_time"], 1.15, False, None) == "yes"
    rows[-1]["users_path"] = users(13.0, 1300)
    g = users_goal_figures(rows, "after")
    assert g["users_time"][0] == pytest.approx(13.0 / 11.0)
    assert g["users_peak"][0] == pytest.approx(1.3)
    assert g["users_peak"][1].startswith("worst: joint.off")
    assert verdict(g["users_time"], 1.15, False, None) == "no"


def test_a_failed_whole_command_counts_against_the_users_goals(rows):
    rows[-1]["users_path"] = {"error": "stopped by the driver", "status": "killed"}
    figure = users_goal_figures(rows, "after")["users_time"]
    assert figure[2] is False and "did not finish: joint.off" in figure[1]


def test_no_users_path_no_users_goals(rows):
    for r in rows:
        r.pop("users_path", None)
    assert users_goal_figures(rows, "after") == {}
    assert not any("users' path" in line for line in goals_table(rows, False, None))


def test_goals_table_rows_and_verdicts(rows):
    lines = goals_table(rows, False, None)
    assert lines[:2] == ["| goal | target | measured | met |", "| --- | --- | ---: | --- |"]
    assert "| delfs / floor, 2D (segments2d-400000, 4,000,000 vertices) | <= 2 (our goal 1.5) | 5.00 " \
           "| no (our goal: no) |" in lines
    assert "| peak memory / floor's, 3D (largest finished 3D input, joint.off) | <= 1.5 | 0.98 | yes |" in lines
    users_lines = [line for line in lines if line.startswith("| the users' path: whole command / in-process time")]
    assert users_lines and users_lines[0].endswith("| <= 1.15 | 1.10 | yes |")
    assert "| output-size measure (issue 11), 3D | <= 2 | not measured in this run | - |" in lines


def test_goals_table_with_before(rows):
    rows[1]["before"] = dict(rows[1], seconds=80.0)
    del rows[1]["before"]["users_path"]
    lines = goals_table(rows, True, "`abc1234`")
    assert lines[0] == "| goal | target | before (`abc1234`) | after | after / before | met (after) |"
    floor2d = [line for line in lines if line.startswith("| delfs / floor, 2D")][0]
    assert floor2d.endswith("| 10.00 | 5.00 | 0.50 | no (our goal: no) |")
    users_lines = [line for line in lines if line.startswith("| the users' path: whole command / in-process time")]
    assert users_lines[0].endswith("| <= 1.15 | - | 1.10 | - | yes |")
