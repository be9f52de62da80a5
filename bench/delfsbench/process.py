# SPDX-License-Identifier: GPL-3.0-or-later
"""One measured process: its stdout, wall-clock seconds and peak resident memory (the
rusage os.wait4 gives for it alone), and medians over several runs."""

import collections
import json
import os
import resource
import statistics
import sys
import time

Run = collections.namedtuple("Run", "out wall peak_kib code")


def log(message):
    """What the driver says while it runs (stderr)."""
    print(message, file=sys.stderr, flush=True)


class Timeout(RuntimeError):
    pass


def median(values):
    return statistics.median(values)


def med(results, key):
    """The median of one key over several JSON results."""
    return median([r[key] for r in results])


def last_json(out):
    """The JSON object on the last line a process printed (delfs-bench prints one)."""
    return json.loads(out.strip().splitlines()[-1])


def measure(config, cmd, cwd=None, timeout=None, ok_codes=(0,)):
    """Runs cmd once; returns a Run (stdout, wall seconds, peak RSS KiB from wait4, exit
    code). Raises Timeout (after killing it) past `timeout` seconds, RuntimeError on an
    exit code not in ok_codes. The process's address space is limited to config.mem_limit
    bytes (a shared machine: a run that would take all its memory fails instead)."""
    start = time.perf_counter()
    out_path = os.path.join(config.work, "stdout.tmp")
    err_path = os.path.join(config.work, "stderr.tmp")
    with open(out_path, "w") as out_f, open(err_path, "w") as err_f:
        pid = os.fork()
        if pid == 0:
            try:
                if cwd:
                    os.chdir(cwd)
                if config.mem_limit:
                    resource.setrlimit(resource.RLIMIT_AS, (config.mem_limit, config.mem_limit))
                os.dup2(out_f.fileno(), 1)
                os.dup2(err_f.fileno(), 2)
                os.execvp(cmd[0], cmd)
            finally:
                os._exit(127)
        while True:
            done, status, usage = os.wait4(pid, os.WNOHANG if timeout else 0)
            if done:
                break
            if timeout and time.perf_counter() - start > timeout:
                os.kill(pid, 9)
                os.wait4(pid, 0)
                raise Timeout(f"did not finish in {timeout:.0f} s")
            time.sleep(0.0005 if time.perf_counter() - start < 0.5 else 0.01)
    wall = time.perf_counter() - start
    with open(out_path) as f:
        out = f.read()
    code = os.waitstatus_to_exitcode(status)
    if code not in ok_codes:
        with open(err_path) as f:
            err = f.read()
        how = f"killed by signal {-code}" if code < 0 else f"exit code {code}"
        raise RuntimeError(f"{os.path.basename(cmd[0])} failed ({how}): {err.strip()[-300:]}")
    return Run(out, wall, usage.ru_maxrss, code)


def repeat(config, cmd, reps, cwd=None, parse_json=True, timeout=None):
    """Runs cmd reps times; returns (the JSONs or stdouts, median wall, median peak KiB)."""
    results, walls, peaks = [], [], []
    for _ in range(reps):
        run = measure(config, cmd, cwd, timeout)
        walls.append(run.wall)
        peaks.append(run.peak_kib)
        results.append(last_json(run.out) if parse_json else run.out)
    return results, median(walls), median(peaks)
