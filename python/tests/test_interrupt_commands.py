"""Ctrl-C in the long commands (issue 28): tune, alone and in batch.tune, stops within a second
of a SIGINT with KeyboardInterrupt instead of finishing first (it ran on for minutes)."""
import os
import signal
import threading
import time
from pathlib import Path

import pytest

import jaia_aie

LOG = Path(__file__).resolve().parents[2] / "data" / "lake_turns.csv"  # 600 s: tune takes seconds
# The bound the issue sets; a stop waits for at most one tuning evaluation (a pass over 9000
# rows, about a millisecond) plus the 20 ms the waiting thread sleeps between signal checks.
PROMPT_S = 1.0
BATCH_PROMPT_S = 5.0  # test_ctrl_c_stops_batch_tune_promptly


def seconds_to_stop(delay_s, call):
    """Runs call() with a SIGINT sent to this process after delay_s; returns the seconds from the
    signal to the KeyboardInterrupt. The call must not finish first (pytest.raises fails)."""
    sent = []

    def send():
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(delay_s, send)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            call()
    finally:
        timer.cancel()
    assert sent, "the call raised KeyboardInterrupt before the signal"
    return time.monotonic() - sent[0]


@pytest.mark.usefixtures("sigint_handled")
def test_ctrl_c_stops_tune_promptly():
    assert seconds_to_stop(0.3, lambda: jaia_aie.tune(LOG, warnings=False)) <= PROMPT_S
    # The next call runs as usual: the request was for the stopped work only.
    result = jaia_aie.tune(LOG, channels="surge", warnings=False)
    assert result["channels"]["surge"]["evaluations"] > 0


@pytest.mark.usefixtures("sigint_handled")
def test_ctrl_c_stops_batch_tune_promptly():
    pytest.importorskip("distributed")
    from jaia_aie import batch

    # The cluster's threads run the tunes; the signal reaches the calling thread only.
    # Eight tunes on the two threads: ~12 s of work (two took 2.9 s on an idle machine, the
    # cluster starting included), so ~10 s remain after the signal at 2 s. Stopping includes
    # closing the cluster (2.5 s measured), hence the batch's bound of 5 s, half the remaining work.
    assert seconds_to_stop(2.0, lambda: batch.tune([LOG] * 8)) <= BATCH_PROMPT_S
