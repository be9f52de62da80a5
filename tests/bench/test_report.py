# SPDX-License-Identifier: GPL-3.0-or-later
"""report: BENCHMARKS.md from hand-made rows, with and without the users' path."""
import pytest

from delfsbench.config import Config
from delfsbench.report import report
from delfsbench.template import Pieces


@pytest.fixture
def rows(row):
    def oracle():
        return {"seconds": 10.0, "extrapolated": False, "queries": 10}
    peers2d = dict(cgal_seconds=0.01, cgal_vertices=20, oracle=oracle(), oracle_bvh=oracle())
    peers3d = dict(oracle=oracle(), oracle_bvh=oracle(), measure={"measured": False, "reason": "skipped"},
                   tetgen_p={"switches": "-p", "seconds": 0.1, "points": 5},
                   tetgen_pq={"switches": "-pq", "error": "tetgen failed"})
    return [row("segments2d-1100", "segments2d", 10_000, 0.1, **peers2d),
            row("wheels3d-1", "wheels3d", 10_000, 1.0, **peers3d),
            row("joint.off", "cad", 20_000, 2.0, reps=1, **peers3d)]


def config():
    return Config(build="b", work="w", bench="b/delfs-bench", delfs="b/delfs", command="bench/run.py --quick",
                  after_name="`abc1234`", cgal_version="5.5.1", tetgen_version="TetGen (x)", cad_time_limit=20.0)


def write(rows):
    return report(Pieces(), config(), rows, "PROFILES", "HEAP", "2026-01-01 00:00 UTC")


def test_report_without_users_path_has_none_of_it(rows):
    text = write(rows)
    assert text.startswith("# delfs benchmarks\n\nWritten by `bench/run.py --quick` (bench/run.py) on "
                           "2026-01-01 00:00 UTC, on ")
    assert "3 runs per measurement, medians (one run for joint.off). CGAL 5.5.1, TetGen (x)." in text
    assert "users' path" not in text
    assert "\n\n\n" not in text and text.endswith(").\n\n")
    assert "- **CAD parts** run with `--time-limit 20` and `--max-vertices 5000000`" in text
    assert "## CAD parts\n\nThe triangulated" in text
    assert "## Where time goes\n\nPROFILES\n\n## Where memory goes\n\nHEAP\n\n## Measured by hand" in text
    assert "- wheels3d-1: not measured: skipped." in text


def test_report_with_users_path_has_its_table_and_goals(rows):
    rows[2]["users_path"] = {"seconds": 2.5, "peak_kib": 1100, "bytes": 10 ** 6, "runs": [2.5],
                             "status": "complete"}
    text = write(rows)
    assert "\n- **the users' path**: the command users run" in text
    assert "\n## The users' path\n\n" in text
    assert "| joint.off | 2.00 | 2.50 | 1.25 | 2.00 | 1.25 | 1.0 | 1.1 | 1.07 | 1.0 |" in text
    assert "| **goal** (worst of the CAD parts and segments2d-1100: at most 1.15 and 1.2) |  |  " \
           "| 1.25 (no) |  |  |  |  | 1.07 (yes) |  |" in text
    assert "| the users' path: whole command / in-process time (worst: joint.off, of 1 inputs: the CAD parts " \
           "and segments2d-1100) | <= 1.15 | 1.25 | no |" in text
    assert "\n\n\n" not in text
