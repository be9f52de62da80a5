# SPDX-License-Identifier: GPL-3.0-or-later
"""tables: the report's tables from hand-made rows."""
from delfsbench import tables


def test_cost_table_row(row):
    r = row("wheels3d-1", "wheels3d", 1000, seconds=0.5, floor_seconds=0.25, peak_kib=2048, floor_peak_kib=1024)
    lines = tables.cost_table([r])
    assert len(lines) == 3
    assert lines[2] == "| wheels3d-1 | 35 | 1,000 | 0.500 | 0.250 | 2.00 | 500.00 | 2.0 | 1.0 | 2.00 | 2097 | 1049 |"


def test_users_path_table_rows_and_goal_row(row):
    users = {"seconds": 2.4, "peak_kib": 2200, "bytes": 3_500_000, "runs": [2.4], "status": "complete"}
    r = row("joint.off", "cad", 1000, seconds=1.5, seconds_read=0.5, seconds_execute=2.4 / 1.2, peak_kib=2048,
            users_path=users)
    older = row("casting.off", "cad", 1000, seconds=1.5, seconds_read=0.5, peak_kib=2048, users_path=users)
    missing = row("wedge-1.smesh", "real3d", 100, seconds=0.1, users_path={"error": "x", "status": "failed"})
    lines = tables.users_path_table([r, older, missing], False, ("**goal**", "1.20 (no)", "1.07 (yes)"))
    assert lines[0].startswith("| input | in-process s (read + estimate + result) | whole command s "
                               "| whole / in-process | read + steps s | whole / (read + steps) |")
    assert lines[1] == "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
    assert lines[2] == "| joint.off | 2.00 | 2.40 | 1.20 | 2.00 | 1.20 | 2.0 | 2.1 | 1.07 | 3.5 |"
    # A binary without the library call's seconds: read + steps stand for it.
    assert lines[3] == "| casting.off | 2.00 | 2.40 | 1.20 | 2.00 | 1.20 | 2.0 | 2.1 | 1.07 | 3.5 |"
    assert lines[4] == "| wedge-1.smesh | 0.100 | failed | - | 0.100 | - | 1.0 | - | - | - |"
    assert lines[5] == "| **goal** |  |  | 1.20 (no) |  |  |  |  | 1.07 (yes) |  |"


def test_users_path_table_with_before(row):
    users = {"seconds": 2.0, "peak_kib": 1024, "bytes": 0, "runs": [2.0], "status": "complete"}
    before = row("x", "cad", 1000, seconds=3.0, seconds_read=1.0, peak_kib=1024,
                 users_path=dict(users, seconds=8.0))
    r = row("x", "cad", 1000, seconds=1.0, seconds_read=1.0, peak_kib=1024, users_path=users, before=before)
    lines = tables.users_path_table([r], True, ("goal", "-", "-"))
    assert lines[0].endswith("| before: whole command s | before: whole / in-process "
                             "| before: whole command peak MiB | before: whole / in-process |")
    assert lines[2] == "| x | 2.00 | 2.00 | 1.00 | 2.00 | 1.00 | 1.0 | 1.0 | 1.00 | 0.0 | 8.00 | 2.00 | 1.0 | 1.00 |"
    assert len(lines[1].split("|")) == len(lines[2].split("|")) == len(lines[3].split("|"))


def test_step2b_table_says_when_step_2b_was_not_reached(row):
    reached = row("a", "wheels3d", 1000, 1.0, step2b_rate=500.0, step2b_inserted=800, step2b_seconds=1.6)
    lines = tables.step2b_table([reached, row("b", "wheels3d", 10, 1.0)], 1000.0, False)
    assert lines[2] == "| a | 800 | 1.60 | 500 | 0.50 | 80% | 1600.0 |"
    assert lines[3] == "| b | Step 2b not reached | - | - | - | - | - |"


def test_before_after_table_marks_a_failed_before(row):
    r = row("a", "cad", 1000, 1.0, before={"error": "boom", "status": "killed"})
    lines = tables.before_after_table([r])
    assert lines[2].startswith("| a | killed | 1,000 | - | 1.00 | - | - | 1.0 | - |")
    assert tables.before_errors([r]) == ["- before on a: boom"]


def test_output_size_notes_name_the_unmeasured(row):
    a = row("a", "wheels3d", 10, 1.0, measure={"measured": False, "reason": "too slow"})
    b = row("b", "wheels3d", 10, 1.0, measure={"measured": True, "measure": 4.2, "bounds_hold": True,
                                                "median_ratio_to_upper_bound": 0.25})
    assert tables.output_size_notes([a, b]) == ["- a: not measured: too slow."]
    assert tables.output_size_table([a, b], False)[3] == "| b | 35 | 10 | - | - | - | 0.3 | 4.20 | 0.250 | yes |"


def test_exponents_table_needs_finished_runs_of_10k_vertices(row):
    rows = [row("w1", "wheels3d", 10_000, 1.0), row("w2", "wheels3d", 100_000, 10.0),
            row("w3", "wheels3d", 1_000_000, 1000.0, status="time-budget")]
    lines = tables.exponents_table(rows)
    assert lines[2] == "| segments2d | 0 | - | - |"
    assert lines[3] == "| wheels3d | 2 | 10,000 to 100,000 | 1.00 |"


def test_steps_table_takes_the_steps_from_the_runs(row):
    a = row("a", "wheels3d", 1000, 1.0, steps={"0": 0.5, "1a": 1.0, "2b": 3.0})
    b = row("b", "wheels3d", 1000, 1.0, steps={"0": 0.25, "1b": 2.0})
    lines = tables.steps_table([a, b])
    assert lines[0] == "| input | 0 | 1a | 2b | 1b |"
    assert len(lines) == 4
    assert "| - |" in lines[3]  # a step b did not run
