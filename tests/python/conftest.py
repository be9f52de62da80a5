# SPDX-License-Identifier: GPL-3.0-or-later
"""Shared fixtures of the Python tests (run by ctest: CMakeLists.txt, "Python bindings").

Environment: PYTHONPATH holds the build's python/ folder (the module delfs); DELFS_BINARY
is the delfs executable (default build/release/delfs); DELFS_DATA_DIR the real input files
(default <source>/../shared/data; tests marked needs_data are skipped when it is absent);
DELFS_NODE_DIR where scripts/install-triangle-wasm.sh installs Triangle (default
build/release/node).
"""
import functools
import io
import os
import pathlib
import re
import subprocess
import threading

import numpy as np
import pytest

import delfs

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
DATA_DIR = pathlib.Path(os.environ.get("DELFS_DATA_DIR") or SOURCE_DIR.parent / "shared" / "data")
BINARY = pathlib.Path(os.environ.get("DELFS_BINARY", SOURCE_DIR / "build" / "release" / "delfs"))
NODE_DIR = pathlib.Path(os.environ.get("DELFS_NODE_DIR", SOURCE_DIR / "build" / "release" / "node"))


def pytest_configure(config):
    config.addinivalue_line("markers", "needs_data: reads the real input files of DELFS_DATA_DIR")


def pytest_collection_modifyitems(config, items):
    if DATA_DIR.is_dir():
        return
    if os.environ.get("CI") == "true" and any("needs_data" in item.keywords for item in items):
        raise pytest.UsageError(f"the real input files are not in {DATA_DIR} "
                                "(CI=true: they must be; set DELFS_DATA_DIR)")
    skip = pytest.mark.skip(reason=f"{DATA_DIR} (DELFS_DATA_DIR) is absent")
    for item in items:
        if "needs_data" in item.keywords:
            item.add_marker(skip)


@pytest.fixture(scope="session")
def delfs_binary():
    assert BINARY.is_file(), f"{BINARY} is missing: build with cmake --build --preset release"
    return str(BINARY)


def run_cli(*args, check=True):
    """Runs the delfs executable; returns the CompletedProcess (text)."""
    p = subprocess.run([str(BINARY), *map(str, args)], capture_output=True, text=True)
    if check:
        assert p.returncode == 0, p.stderr
    return p


def fine_plc(points=4000, height=1e-6):
    """A 2D PLC whose estimate inserts about 9 vertices per point (4000 points: some 35,000
    vertices, under a second here): `points` points `height` above a segment of length 1."""
    xs = np.linspace(0.001, 0.999, points)
    return delfs.Plc2(np.vstack([[[0, 0], [1, 0]], np.c_[xs, np.full(len(xs), height)]]), [[0, 1]])


def other_threads_run_during(run):
    """Calls run(progress) and checks that another Python thread ran while it did, that is
    that the run released the GIL; returns what run returned.

    A second Python thread writes bars ("|") into a buffer while the run reports progress
    into the same buffer through print, which is C code: a progress call runs no Python
    bytecode, so it gives no other thread a chance to run. Had the run kept the GIL between
    its progress calls, no bar could come between the first progress line and the last; with
    the GIL released, the other thread writes bars all along. (Checked by building the module
    without its gil_scoped_release: the test then fails.)"""
    buf = io.StringIO()
    done = threading.Event()

    def bars():
        while not done.is_set():
            buf.write("|")

    helper = threading.Thread(target=bars)
    helper.start()
    try:
        out = run(functools.partial(print, file=buf))
    finally:
        done.set()
        helper.join()
    lines = list(re.finditer(r"[a-z0-9]+ \d+ \d+ \S+\n", buf.getvalue()))
    assert len(lines) >= 3, "the run was too short to see progress"
    between = buf.getvalue()[lines[0].end():lines[-1].start()]
    assert between.count("|") > 0, "no other thread ran during the run: the GIL was held"
    return out
