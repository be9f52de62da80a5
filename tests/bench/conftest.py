# SPDX-License-Identifier: GPL-3.0-or-later
"""Shared helpers of the tests of bench/delfsbench (run by ctest: CMakeLists.txt,
"bench driver"): the package on sys.path, and rows of results.json made by hand."""
import os
import sys

import pytest

BENCH_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "bench")
sys.path.insert(0, BENCH_DIR)


def make_row(label, family, vertices, seconds, floor_seconds=1.0, dimension=None, **extra):
    """A row as measure.run_case makes it, with the figures the tests need: the rest of a
    real row's keys are filled with plain values."""
    dim = dimension or (2 if family in ("segments2d", "real2d") else 3)
    row = dict(family=family, label=label, dimension=dim, input=f"in/{label}", reps=3, cad=family == "cad",
               scaling_only=False, triangles=None, points=10, segments=20, faces=0 if dim == 2 else 5,
               vertices=vertices, status="complete", seconds=seconds, seconds_read=0.0, peak_kib=1024,
               runs=[seconds], features=35 if dim == 3 else 30, floor_seconds=floor_seconds,
               floor_peak_kib=1024)
    if dim == 3:
        row["steps"] = {"0": 0.0, "1a": 0.0, "1b": 0.0, "2a": 0.0, "2b": 0.0}
    row.update(extra)
    return row


@pytest.fixture
def row():
    return make_row
