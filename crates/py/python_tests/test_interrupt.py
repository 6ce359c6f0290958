"""Ctrl-C and progress through Python: a SIGINT to a process running a sweep raises
KeyboardInterrupt there, every finished row stays in the journal, the lock is free and a resume
finishes byte-identical to an uninterrupted sweep; progress reaches a callable as (done, total)
and `progress=True` writes through `sys.stderr` (nothing behind Python's back)."""

import concurrent.futures
import contextlib
import io
import os
import signal
import subprocess
import sys
import time

import pytest

import forage
from conftest import SMALL

GRID = dict(strategies=["m-agu", "greedy"], topologies=["none", "ring"], robots=[6, 8],
            challenges=["step-up"], reps=20, seed=5, steps=30000)

CHILD = """
import signal, sys, forage
# A process started without job control inherits SIGINT ignored; a user's shell does not.
signal.signal(signal.SIGINT, signal.default_int_handler)
grid = dict(strategies=["m-agu", "greedy"], topologies=["none", "ring"], robots=[6, 8],
            challenges=["step-up"], reps=20, seed=5, steps=30000)
try:
    forage.sweep(**grid, out=sys.argv[1], jobs=1)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(3)
print("finished", flush=True)
"""


def rows(path):
    if not os.path.exists(path):
        return 0
    with open(path, encoding="utf-8") as fh:
        return max(sum(1 for _ in fh) - 1, 0)


def test_a_sigint_stops_a_sweep_keeps_its_rows_and_a_resume_finishes_it(tmp_path):
    want = tmp_path / "whole"
    forage.sweep(**GRID, out=str(want))
    total = 2 * 2 * 2 * 20
    out = tmp_path / "cut"
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(out)], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    partial = out / "episodes.partial.csv"
    # Wait by rows, not by time: the interrupt comes once 20 rows are on disk.
    deadline = time.monotonic() + 300
    while rows(partial) < 20 and child.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    seen = rows(partial)
    child.send_signal(signal.SIGINT)
    stdout, stderr = child.communicate(timeout=300)
    if (out / "episodes.csv").exists():
        # The whole sweep ended before the signal landed (a loaded machine can starve the
        # watching thread): nothing was left to interrupt, and the folder is finished.
        assert child.returncode in (0, 3), stderr
    else:
        assert child.returncode == 3 and "interrupted" in stdout, (child.returncode, stderr)
        kept = rows(partial)
        assert seen <= kept < total, (seen, kept)
        assert not (out / "episodes.csv").exists(), "not finished"
        # The lock is free: a resume in this process takes it and finishes the sweep.
        s = forage.sweep(out=str(out), resume=True)
        assert s.ran == total - kept
    assert (out / "episodes.csv").read_bytes() == (want / "episodes.csv").read_bytes()


def test_progress_reaches_a_callable_and_the_bar_goes_through_sys_stderr(tmp_path):
    seen = []
    small = dict(GRID, reps=3)
    forage.sweep(**small, out=str(tmp_path / "a"), progress=lambda d, t: seen.append((d, t)))
    total = 2 * 2 * 2 * 3
    assert seen and seen[-1] == (total, total), seen
    assert all(t == total for _, t in seen)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen), "monotonic"
    ticks = []
    forage.run_many([dict(robots=4, steps=200, seed=s) for s in range(6)],
                    progress=lambda d, t: ticks.append((d, t)))
    assert ticks[-1] == (6, 6)
    buf = io.StringIO()
    with contextlib.redirect_stderr(buf):
        forage.sweep(**small, out=str(tmp_path / "b"), progress=True)
    text = buf.getvalue()
    assert f"{total}/{total}" in text, text
    # An exception in the callback stops the sweep and comes back to the caller.

    def boom(done, total):
        if done >= 2:
            raise ValueError("stop here")

    try:
        forage.sweep(**GRID, out=str(tmp_path / "c"), progress=boom)
    except ValueError as e:
        assert "stop here" in str(e)
    else:
        raise AssertionError("the callback's exception was swallowed")
    # Stopped (or, on a starved watcher, finished before the callback ran): either way a
    # resume gives the uninterrupted bytes.
    forage.sweep(out=str(tmp_path / "c"), resume=True)
    forage.sweep(**GRID, out=str(tmp_path / "d"))
    assert (tmp_path / "c" / "episodes.csv").read_bytes() == (
        tmp_path / "d" / "episodes.csv").read_bytes()


class Stop(Exception):
    """What a progress callback raises to stop a sweep."""


def read(p):
    with open(p, "rb") as f:
        return f.read()


def test_an_exception_of_the_callback_stops_an_executor_sweep_and_comes_back(tmp_path):
    def stop_at_second(done, total):
        if done == 2:
            raise Stop

    cut = tmp_path / "cut"
    with concurrent.futures.ThreadPoolExecutor(1) as ex:
        with pytest.raises(Stop):
            forage.sweep(**SMALL, out=str(cut), executor=ex, progress=stop_at_second,
                         bootstrap=20)
    # No row was taken after the exception; the folder is unfinished and resumes.
    assert rows(cut / "episodes.partial.csv") == 2
    assert not (cut / "episodes.csv").exists()
    assert forage.sweep(out=str(cut), resume=True).ran == 8 - 2
    forage.sweep(**SMALL, out=str(tmp_path / "whole"), bootstrap=20)
    assert read(cut / "episodes.csv") == read(tmp_path / "whole" / "episodes.csv")


@pytest.mark.parametrize("through", ["in-process", "executor"])
def test_an_exception_at_the_last_episode_comes_back_and_the_folder_is_ranked(tmp_path,
                                                                              through):
    def stop_at_last(done, total):
        if done == total:
            raise Stop

    whole = tmp_path / "whole"
    forage.sweep(**SMALL, out=str(whole), bootstrap=20)
    cut = tmp_path / "cut"
    with concurrent.futures.ThreadPoolExecutor(1) as ex:
        with pytest.raises(Stop):
            forage.sweep(**SMALL, out=str(cut), progress=stop_at_last, bootstrap=20,
                         executor=ex if through == "executor" else None)
    for f in ("episodes.csv", "borda.csv", "borda.md"):
        assert read(cut / f) == read(whole / f), f
