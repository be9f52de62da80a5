#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""delfs benchmarks: runs every measurement of BENCHMARKS.md and writes that file and
bench/scaling.svg (`make bench`; see BENCHMARKS.md for what each figure means).

Every command runs in its own process, several times; the figures are medians. Times
are the in-process seconds each program reports for the part named (delfs-bench prints
them), or the whole process's wall-clock seconds for programs that report none (TetGen,
and `delfs estimate`, the command users run, measured beside each delfs-bench run); peak
memory is each process's maximum resident set (wait4). The inputs are generated
deterministically by delfs-bench or taken from ../shared/data/.

With --before REV, REV's delfs-bench and delfs are built in a git worktree under build/
and every delfs figure (time, vertices, memory, Step 2b rate, output-size measure, the
users' path) is measured with both binaries in the same run, interleaved per input
(before, after, before, after, ...).

The driver is the package bench/delfsbench (its __init__ lists the modules); the report's
text is bench/BENCHMARKS.md.in.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from delfsbench.cli import main  # noqa: E402

if __name__ == "__main__":
    main(__doc__.splitlines()[0])
