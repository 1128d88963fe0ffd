"""`clamp.run` against `clamp run` on the same experiment (the same metrics and files,
timings aside), and the GIL released while learning and solving: a Python thread keeps
running while another thread is inside a long native call."""

import ctypes
import json
import sys
import threading
import time

import numpy as np
import pytest

import clamp
from test_pipeline import _report_without_timing

EXPERIMENT = """
name = "tiny"
learner = "batch"
weight = "obstacle-hinge"
solver = "gauss-newton"
[data]
scenario = "reaching"
seed = 4
demos = 5
[preprocess]
steps = 20
[[case]]
name = "same"
scene = "room"
[[case]]
name = "displaced"
scene = "room_displaced"
start = [0.1, -0.05, 0.15]
"""


def _files(folder):
    """Every file below `folder` by its relative path, but the figures."""
    return {str(p.relative_to(folder)): p for p in sorted(folder.rglob("*"))
            if p.is_file() and p.suffix not in (".svg", ".png")}


def test_run_matches_cli(cli, tmp_path):
    exp = tmp_path / "tiny.toml"
    exp.write_text(EXPERIMENT)
    cli("run", exp, "--out", tmp_path / "cli")
    metrics = clamp.run(str(exp), out=str(tmp_path / "py"))
    cli_files, py_files = _files(tmp_path / "cli"), _files(tmp_path / "py")
    assert sorted(py_files) == sorted(cli_files)
    assert "metrics.json" in py_files and any(f.endswith("prior.json") for f in py_files)
    on_disk = json.loads(py_files["metrics.json"].read_text())
    assert metrics == on_disk
    cli_metrics = json.loads(cli_files["metrics.json"].read_text())
    assert _report_without_timing(metrics) == _report_without_timing(cli_metrics)
    for name, path in py_files.items():
        if name.endswith((".csv", "prior.json", ".toml")):
            assert path.read_bytes() == cli_files[name].read_bytes(), name


def _longest_pause_while(call):
    """Run `call` in a thread while this one counts; the call's duration (s), how often
    this thread counted during it and the longest pause between two of its counts (s)."""
    counting, done = threading.Event(), threading.Event()
    box = {}

    def worker():
        counting.wait()  # the call starts only once this thread is counting
        t0 = time.perf_counter()
        call()
        box["seconds"] = time.perf_counter() - t0
        done.set()

    thread = threading.Thread(target=worker)
    thread.start()
    count, longest, last = 0, 0.0, time.perf_counter()
    counting.set()
    while not done.is_set():
        now = time.perf_counter()
        longest = max(longest, now - last)
        last = now
        count += 1
    # The pause up to seeing the call done (a held GIL stops this thread there too).
    longest = max(longest, time.perf_counter() - last)
    thread.join()
    return box["seconds"], count, longest


def _check_released(call):
    """Assert that `call` releases the GIL (see `test_check_released_catches_a_held_gil`)."""
    # Long enough (20 of Python's 5 ms switch intervals) that a held GIL would stop this
    # thread for most of it.
    seconds, count, longest = _longest_pause_while(call)
    assert seconds > 20 * sys.getswitchinterval(), f"the call took {seconds:.3f} s: too short to tell"
    assert count > 1000, (seconds, count)
    assert longest < 0.5 * seconds, (
        f"this thread stopped for {longest:.3f} s of the {seconds:.3f} s call: the GIL was held"
    )


def test_check_released_catches_a_held_gil():
    # libc's usleep through ctypes.PyDLL holds the GIL; through CDLL it releases it.
    libc_held, libc_free = ctypes.PyDLL(None), ctypes.CDLL(None)
    with pytest.raises(AssertionError, match="the GIL was held"):
        _check_released(lambda: libc_held.usleep(300_000))
    _check_released(lambda: libc_free.usleep(300_000))


def _long_demos(k=12, n=1500):
    t = np.linspace(0.0, 3.0, n)
    return [(t, np.column_stack([np.sin(t + 0.01 * j), np.cos(2 * t), 0.1 * j * t])) for j in range(k)]


def test_gil_released_while_learning():
    demos = _long_demos()
    _check_released(lambda: clamp.learn(demos, align="dtw", steps=200))


def test_gil_released_while_solving():
    t = np.linspace(0.0, 2.0, 81)
    demos = [(t, np.column_stack([0.5 - 0.25 * t, -0.3 * t + 0.01 * k, 0.2 + 0.02 * k * t])) for k in range(6)]
    prior = clamp.learn(demos, steps=500)
    scene = clamp.Scene([clamp.Box([0.1, 0.1, 0.1], [0.25, -0.3, 0.1])])
    # The slowest solver, directly on the fine grid: a call long enough to tell (the
    # release of the GIL is the same for every solver).
    _check_released(lambda: clamp.reproduce(prior, scene=scene, start=[0.5, 0.0, 0.2], goal=[0.0, -0.6, 0.25],
                                            solver="clarabel-sqp", coarse="off"))
