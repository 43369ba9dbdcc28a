# SPDX-License-Identifier: GPL-3.0-or-later
"""The GIL is released during builds and validation; progress callbacks and Ctrl-C cancel."""

import _thread
import threading
import time

import numpy as np
import pytest

import ballmesh


def long_balls(ubiquitin):
    """Enough work for a few seconds at 1e-4: the molecule four times over, side by side."""
    balls = ballmesh.import_balls(ubiquitin)
    span = balls[:, 0].max() - balls[:, 0].min() + 10
    return np.vstack([balls + [k * span, 0, 0, 0] for k in range(4)])


def test_two_threads_build_at_once_and_get_the_meshes_of_one(ubiquitin):
    balls = ballmesh.import_balls(ubiquitin)
    alone = ballmesh.build_mesh(balls, relative_tolerance=2e-4, threads=1)
    results, spans = [None, None], [None, None]

    def work(k):
        start = time.perf_counter()
        results[k] = ballmesh.build_mesh(balls, relative_tolerance=2e-4, threads=1)
        spans[k] = (start, time.perf_counter())

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    # While both build, this thread keeps running Python: it could not if a build held the GIL.
    ticks = []
    while any(t.is_alive() for t in threads):
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    for t in threads:
        t.join()
    for r in results:
        assert np.array_equal(r.vertices, alone.vertices) and np.array_equal(r.triangles, alone.triangles)
    # The two builds overlapped, and this thread ran all through them.
    overlap_start, overlap_end = max(s for s, _ in spans), min(e for _, e in spans)
    assert overlap_end > overlap_start
    inside = [t for t in ticks if spans[0][0] < t < spans[0][1]]
    assert len(inside) >= 10
    assert max(inside) - min(inside) > 0.5 * (spans[0][1] - spans[0][0])


def test_validation_releases_the_gil_too(ubiquitin):
    balls = ballmesh.import_balls(ubiquitin)
    mesh = ballmesh.build_mesh(balls, relative_tolerance=1e-2)
    span, ticks = [None, None], []

    def work():
        span[0] = time.perf_counter()
        ballmesh.validate(balls, mesh, threads=1, volume_samples=2_000_000)
        span[1] = time.perf_counter()

    t = threading.Thread(target=work)
    t.start()
    while t.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    t.join()
    inside = [x for x in ticks if span[0] < x < span[1]]
    assert len(inside) >= 10 and max(inside) - min(inside) > 0.5 * (span[1] - span[0])


def test_a_progress_callback_sees_the_stages_and_can_cancel(ubiquitin):
    balls = ballmesh.import_balls(ubiquitin)
    seen = []
    ballmesh.build_mesh(balls, progress=lambda stage, fraction: seen.append((stage, fraction)))
    stages = [s for s, _ in seen]
    assert "patches" in stages and all(0.0 <= f <= 1.0 for _, f in seen)
    calls = []

    def stop(stage, fraction):
        calls.append(stage)
        return False

    with pytest.raises(ballmesh.CancelledError) as caught:
        ballmesh.build_mesh(balls, progress=stop)
    assert caught.value.code == "Cancelled" and len(calls) == 1


def test_an_exception_in_the_callback_stops_the_build_and_is_raised(ubiquitin):
    balls = ballmesh.import_balls(ubiquitin)

    def fail(stage, fraction):
        raise LookupError("stop here")

    with pytest.raises(LookupError, match="stop here"):
        ballmesh.build_mesh(balls, progress=fail)
    with pytest.raises(ballmesh.InvalidArgumentError, match="callable"):
        ballmesh.build_mesh(balls, progress=3)


def test_the_librarys_log_reaches_python_logging(ubiquitin, caplog):
    # A build that fails inside build_mesh logs its error before raising it.
    with caplog.at_level("DEBUG", logger="ballmesh"):
        with pytest.raises(ballmesh.InvalidArgumentError) as caught:
            ballmesh.build_mesh(ballmesh.import_balls(ubiquitin), max_triangles=1000)
    logged = [r for r in caplog.records if r.name == "ballmesh" and r.levelname == "ERROR"]
    assert logged and logged[0].getMessage() == caught.value.message


def test_ctrl_c_cancels_a_long_build_with_keyboard_interrupt(ubiquitin):
    balls = long_balls(ubiquitin)
    # The last fraction of each stage, kept by a built-in method: no Python code runs in the
    # callback, so it is the module's own check for Ctrl-C that has to stop the build.
    last = {}
    timer = threading.Timer(0.2, _thread.interrupt_main)  # as a SIGINT to the main thread
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            ballmesh.build_mesh(balls, relative_tolerance=1e-4, progress=last.__setitem__)
    finally:
        timer.cancel()
    # It stopped where the interrupt came, not at the end: the last stage never finished.
    assert last and last.get("cleanup") != 1.0
    # The next build is whole.
    assert ballmesh.build_mesh(balls[:500], mode="paper").triangle_count > 0
