# SPDX-License-Identifier: GPL-3.0-or-later
"""The binaries measured: after's (this tree's build) and, with --before REV, REV's, each
a delfs-bench and a delfs (the command users run)."""

import hashlib
import os
import re
import shutil
import subprocess

from .config import ROOT
from .process import log


class Binary:
    """One program measured: its path, its name in the report ("after" or "before"), and
    the verbs and options its usage text lists, so that an older one is only asked what
    it knows. `usage` is what makes it print that text (delfs-bench: nothing; delfs:
    estimate --help)."""

    def __init__(self, name, path, usage=()):
        self.name, self.path = name, path
        out = subprocess.run([path, *usage], capture_output=True, text=True)
        self.words = set(re.findall(r"--[a-z0-9-]+|(?<=delfs-bench )[a-z]+", out.stdout + out.stderr))

    def knows(self, word):
        return word in self.words


def delfs_command(name, path):
    """The delfs binary as a Binary (its words: what `delfs estimate --help` lists)."""
    return Binary(name, path, ("estimate", "--help"))


def digest(path):
    """The SHA-256 of a file: which binary measured a row (--resume and --redo only mix
    rows of the same binaries)."""
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def build_before(rev, build_root, root=ROOT):
    """Builds REV's delfs-bench and delfs (Release, ccache if present) in a git worktree
    under build/; returns (delfs-bench's path, delfs's path or None if REV's does not
    build, REV's short hash, REV's subject)."""
    wt = os.path.join(build_root, "bench-before")
    if os.path.isdir(os.path.join(wt, ".git")) or os.path.isfile(os.path.join(wt, ".git")):
        subprocess.run(["git", "-C", wt, "checkout", "--quiet", "--detach", "--force", rev], check=True)
    else:
        subprocess.run(["git", "-C", root, "worktree", "add", "--detach", wt, rev], check=True,
                       stdout=subprocess.DEVNULL)
    bdir = os.path.join(wt, "build", "bench")
    config = ["cmake", "-S", wt, "-B", bdir, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
              "-DDELFS_BUILD_BENCH=ON", "-DDELFS_BUILD_TESTS=OFF", "-DDELFS_BUILD_PYTHON=OFF",
              "-DDELFS_INSTALL=OFF"]
    if shutil.which("ccache"):
        config.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
    log(f"[bench] building {rev}'s delfs-bench and delfs in {os.path.relpath(wt, root)}")
    subprocess.run(config, check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", bdir, "-j2", "--target", "delfs-bench"], check=True,
                   stdout=subprocess.DEVNULL)
    delfs = os.path.join(bdir, "delfs")
    if subprocess.run(["cmake", "--build", bdir, "-j2", "--target", "delfs"],
                      stdout=subprocess.DEVNULL).returncode != 0:
        log(f"[bench] {rev}'s delfs does not build: its users' path is not measured")
        delfs = None
    described = subprocess.run(["git", "-C", wt, "log", "-1", "--format=%h%n%s"], check=True,
                               capture_output=True, text=True).stdout.strip().split("\n", 1)
    return os.path.join(bdir, "delfs-bench"), delfs, described[0], described[-1]
