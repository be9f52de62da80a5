# SPDX-License-Identifier: GPL-3.0-or-later
"""Stopping a run by hand: Ctrl-C (SIGINT) during delfs.estimate or a step of
delfs.Refinement2d / delfs.Algorithm4 ends the run early with the partial result marked
"cancelled" and a RuntimeWarning; a second Ctrl-C raises KeyboardInterrupt when the run
returns; a progress callback returning False cancels the same way (python/cancel.h).

In-process, the progress callback sends the SIGINTs (os.kill to this process: delivered
while the run is in C++, deterministic); in a subprocess, they come from outside while a
long run goes on, as a user's Ctrl-C does."""
import json
import os
import signal
import subprocess
import sys
import textwrap
import warnings

import pytest

import delfs
from conftest import SOURCE_DIR, fine_plc

THREE_SQUARES = SOURCE_DIR / "examples" / "3d" / "three-squares.poly"


def interrupting(times):
    """A progress callback that sends this process `times` SIGINTs on its first call."""
    calls = []

    def progress(*_):
        if not calls:
            for _ in range(times):
                os.kill(os.getpid(), signal.SIGINT)
        calls.append(1)
    return progress


@pytest.fixture
def full_2d():
    plc = fine_plc()
    return plc, delfs.estimate(plc)


def test_progress_returning_false_cancels_without_a_warning(full_2d):
    plc, full = full_2d
    calls = []
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = delfs.estimate(plc, progress=lambda *a: calls.append(a) or False)
    assert len(calls) == 1
    assert r.status == "cancelled" and r.partial and r.stopped_in_step == "refine"
    assert r.stop_message.startswith("cancelled in the refinement step")
    assert len(plc.points) < len(r.vertices) < len(full.vertices)
    # Only False cancels: None (print's return) and other values go on.
    assert delfs.estimate(plc, progress=lambda *a: 0).status == "complete"


def test_an_exception_in_progress_cancels_the_run_and_is_raised():
    seen = []

    def progress(*a):
        seen.append(a)
        raise RuntimeError("enough")
    with pytest.raises(RuntimeError, match="enough"):
        delfs.estimate(fine_plc(), progress=progress)
    assert len(seen) == 1  # the run stopped at once: no second call


def test_ctrl_c_returns_the_partial_result_marked_cancelled_with_a_warning(full_2d):
    plc, full = full_2d
    with pytest.warns(RuntimeWarning, match=r"interrupted \(Ctrl-C\).*'cancelled'"):
        r = delfs.estimate(plc, progress=interrupting(1))
    assert r.status == "cancelled" and r.partial and len(r.vertices) < len(full.vertices)
    with pytest.warns(RuntimeWarning, match="Ctrl-C"):
        r3 = delfs.estimate(delfs.read(THREE_SQUARES), progress=interrupting(1))
    assert r3.status == "cancelled" and r3.partial and r3.stopped_in_step in delfs.Algorithm4.steps


def test_a_second_ctrl_c_raises_keyboard_interrupt():
    with pytest.raises(KeyboardInterrupt):
        delfs.estimate(fine_plc(), progress=interrupting(2))


def test_python_handles_sigint_again_after_the_run():
    with pytest.warns(RuntimeWarning):
        delfs.estimate(fine_plc(), progress=interrupting(1))
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    with pytest.raises(KeyboardInterrupt):
        os.kill(os.getpid(), signal.SIGINT)


def test_a_programs_own_sigint_handler_is_left_alone():
    got = []
    old = signal.signal(signal.SIGINT, lambda *a: got.append(a))
    try:
        r = delfs.estimate(fine_plc(), progress=interrupting(1))
    finally:
        signal.signal(signal.SIGINT, old)
    assert got and r.status == "complete"


def test_ctrl_c_in_a_step_cancels_the_step_and_ends_the_run():
    run = delfs.Refinement2d(fine_plc(), progress=interrupting(1))
    assert run.run_next_step()  # Step 0: no progress call
    with pytest.warns(RuntimeWarning, match="Ctrl-C"):
        assert run.run_next_step()
    assert run.finished and run.status == "cancelled" and run.next_step == ""
    r = run.finish()
    assert r.status == "cancelled" and r.partial and not run.run_next_step()

    run3 = delfs.Algorithm4(delfs.read(THREE_SQUARES), progress=interrupting(1))
    with pytest.warns(RuntimeWarning, match="Ctrl-C"):
        r3 = run3.finish()
    assert r3.status == "cancelled" and run3.finished and run3.finish() is r3


def test_progress_returning_false_in_a_step():
    run = delfs.Algorithm4(delfs.read(THREE_SQUARES), progress=lambda *a: False)
    while run.run_next_step():
        pass
    assert run.status == "cancelled" and run.finish().partial


# A run that reaches its vertex budget of a million (about 6 s here) when not cancelled: 40,000
# points 1e-12 above a segment, each refined towards the segment on some 25 levels. The
# budget ends it if the cancel does not, with another status.
CHILD = textwrap.dedent("""
    import json, sys, warnings
    import numpy as np
    import delfs
    xs = np.linspace(0.001, 0.999, 40_000)
    plc = delfs.Plc2(np.vstack([[[0, 0], [1, 0]], np.c_[xs, np.full(len(xs), 1e-12)]]), [[0, 1]])
    said = []
    def progress(*a):
        if not said:
            said.append(1)
            print("running", flush=True)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        if sys.argv[1] == "estimate":
            r = delfs.estimate(plc, max_vertices=1_000_000, progress=progress)
        else:
            run = delfs.Refinement2d(plc, max_vertices=1_000_000, progress=progress)
            run.run_next_step()
            run.run_next_step()
            r = run.finish()
    print(json.dumps({"status": r.status, "partial": r.partial, "vertices": len(r.vertices),
                      "warnings": [str(w.message) for w in caught]}), flush=True)
""")


@pytest.mark.parametrize("mode", ["estimate", "steps"])
def test_ctrl_c_from_outside_stops_a_long_run(mode):
    p = subprocess.Popen([sys.executable, "-c", CHILD, mode], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline() == "running\n", p.stderr.read()
        p.send_signal(signal.SIGINT)
        # Cancelled within a second or so; the timeout only keeps a failing test from
        # hanging (uncancelled, the vertex budget ends the run with another status).
        out, err = p.communicate(timeout=120)
    finally:
        p.kill()
        p.wait()
    assert p.returncode == 0, err
    r = json.loads(out)
    assert r["status"] == "cancelled" and r["partial"], r
    assert r["vertices"] < 1_000_000
    assert len(r["warnings"]) == 1 and "Ctrl-C" in r["warnings"][0]
