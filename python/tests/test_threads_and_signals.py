"""run() and other threads (issue 28): Ctrl-C stops a long run() within a block of steps; runs of
one filter from two threads are serialised; a call that changes a filter while another thread's
run() steps it is refused."""
import _thread
import threading

import numpy as np
import pytest

import jaia_aie

# Long enough that run() is still going when the other thread acts (the AIE steps at well under
# 1e7 steps/s), short enough to stay a few seconds at most.
LONG = 3_000_000


def increments(n, seed=5):
    return 0.8 + 0.2 * np.random.default_rng(seed).standard_normal(n)


@pytest.mark.usefixtures("sigint_handled")
def test_ctrl_c_interrupts_a_long_run():
    aie = jaia_aie.AdaptiveInputEstimator(channel="surge")
    y = increments(LONG)
    timer = threading.Timer(0.05, _thread.interrupt_main)  # as SIGINT would
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            aie.run(y)
    finally:
        timer.cancel()
    # Stopped at a block boundary, before the end; the filter is usable again.
    assert 0 < aie.steps < LONG
    assert aie.steps % (1 << 16) == 0
    aie.step(1.0)


def test_two_threads_running_one_filter_are_serialised():
    y = increments(200_000)
    shared = jaia_aie.AugmentedKalmanFilter(channel="surge")
    results = []
    threads = [threading.Thread(target=lambda: results.append(shared.run(y)["output"]))
               for _ in range(2)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert shared.steps == 2 * len(y)
    one = jaia_aie.AugmentedKalmanFilter(channel="surge")
    first, second = one.run(y)["output"], one.run(y)["output"]
    # One run after the other, in either order: exactly the sequential results.
    got = sorted(results, key=lambda r: np.array_equal(r, second))
    np.testing.assert_array_equal(got[0], first)
    np.testing.assert_array_equal(got[1], second)


def test_stepping_a_filter_that_another_thread_runs_is_refused():
    aie = jaia_aie.AdaptiveInputEstimator(channel="surge")
    y = increments(LONG)
    worker = threading.Thread(target=aie.run, args=(y,))
    worker.start()
    refused = 0
    while worker.is_alive() and refused == 0:
        try:
            aie.step(1.0)
        except RuntimeError as error:
            assert "run() in another thread" in str(error)
            refused += 1
    worker.join()
    assert refused == 1
