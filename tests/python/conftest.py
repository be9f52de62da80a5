# SPDX-License-Identifier: GPL-3.0-or-later
"""Shared fixtures of the Python tests (run by ctest: CMakeLists.txt, "Python bindings").

Environment: PYTHONPATH holds the build's python/ folder (the module delfs); DELFS_BINARY
is the delfs executable (default build/release/delfs); DELFS_DATA_DIR the real input files
(default <source>/../shared/data; tests marked needs_data are skipped when it is absent);
DELFS_NODE_DIR where scripts/install-triangle-wasm.sh installs Triangle (default
build/release/node).
"""
import os
import pathlib
import subprocess

import pytest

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
