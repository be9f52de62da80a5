# SPDX-License-Identifier: GPL-3.0-or-later
"""The Config of one run of the driver (made by cli from the command line, read by every
other module), and what it learns of the machine and the tree."""

import dataclasses
import os
import platform
import re
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DATA = os.path.normpath(os.path.join(ROOT, "..", "shared", "data"))


@dataclasses.dataclass
class Config:
    """Paths, binaries and options of one run. Measuring reads the paths, binaries and
    limits; the report reads the options it quotes and what the run was (command, after's
    name, inputs measured again)."""
    build: str                      # the build folder holding delfs-bench and delfs
    work: str                       # scratch folder: inputs, results.json, profiles
    bench: str                      # after's delfs-bench
    delfs: str                      # after's delfs (the command users run)
    root: str = ROOT
    data: str = DATA
    tetgen: str = "tetgen"
    tetgen_timeout: int = 120
    mem_limit: int = 0              # address-space limit of every measured process, bytes (0: none)
    reps: int = 3
    oracle_budget: float = 30.0
    measure_budget: float = 120.0
    cad_time_limit: float = 400.0
    cad_max_vertices: int = 5_000_000
    quick: bool = False
    command: str = "make bench"     # how the run was started, as the report names it
    after_name: str = "this tree"   # after's name in the report (`hash`, maybe with changes)
    cgal_version: str = "unknown"
    tetgen_version: str = "TetGen"
    redone: list = dataclasses.field(default_factory=list)  # {"label", "at"} of --redo rows

    def relpath(self, path):
        return os.path.relpath(path, self.root)


def cgal_version(header="/usr/include/CGAL/version.h"):
    try:
        with open(header) as f:
            m = re.search(r'#define CGAL_VERSION\s+(\S+)', f.read())
            return m.group(1) if m else "unknown"
    except OSError:
        return "unknown"


def version_of(cmd):
    """The first line a command prints, "unknown" if none, "not found" if it cannot run."""
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=20)
        text = (out.stdout + out.stderr).strip().splitlines()
        return text[0] if text else "unknown"
    except (OSError, subprocess.TimeoutExpired):
        return "not found"


def tetgen_version():
    return "TetGen (Debian package " + version_of(["dpkg-query", "-W", "-f=${Version}", "tetgen"]) + ")"


def after_name(root=ROOT):
    """This tree's name in the report: its short hash, and whether it has changes."""
    head = subprocess.run(["git", "-C", root, "log", "-1", "--format=%h"], capture_output=True,
                          text=True).stdout.strip()
    dirty = subprocess.run(["git", "-C", root, "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True).stdout.strip()
    return f"`{head}`" + (" with uncommitted changes" if dirty else "")


def machine():
    cpu = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    mem = 0
    try:
        with open("/proc/meminfo") as f:
            mem = int(f.readline().split()[1]) / 1024 / 1024
    except (OSError, ValueError, IndexError):
        pass
    return f"{os.cpu_count()} cores ({cpu}), {mem:.0f} GiB memory, {platform.system()} {platform.release()}"
