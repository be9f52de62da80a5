# SPDX-License-Identifier: GPL-3.0-or-later
"""Run by tests/python/run_package_test.cmake (CTest test python.package) with PYTHONPATH
set to python/ built against an installed delfs: that module is the one imported, its
version is the package's, and a tiny 2D and 3D estimate come out complete.

    python3 package_check.py BUILD_DIR VERSION
"""
import pathlib
import sys

import delfs

build, version = pathlib.Path(sys.argv[1]).resolve(), sys.argv[2]
where = pathlib.Path(delfs.__file__).resolve()
assert where.parent == build, f"imported {where}, not the module built in {build}"
assert delfs.__version__ == version, f"delfs.__version__ is {delfs.__version__}, the package {version}"

square = delfs.Plc2([[0, 0], [1, 0], [1, 1], [0, 1]], [[0, 1], [1, 2], [2, 3], [3, 0]])
r2 = delfs.estimate(square)
assert r2.status == "complete" and not r2.partial, r2
assert len(r2.estimates) == 4 and (r2.estimates > 0).all()

cube = [[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)]
faces = [[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4], [1, 3, 7, 5]]
r3 = delfs.estimate(delfs.Plc3(cube, faces))
assert r3.status == "complete" and len(r3.estimates) == 8, r3
print(f"delfs {delfs.__version__} from {where}: {r2}, {r3}")
