"""Ctrl-C safety (experiments/supervise.py): a signal sets a flag the runner checks, and
while the manifest is written it waits."""

from __future__ import annotations

import os
import signal

import pytest
from navbench.experiments import supervise
from navbench.experiments.spec import RunSpec


def test_a_signal_is_a_flag_checked_between_steps_and_handlers_come_back():
    before = signal.getsignal(signal.SIGINT)
    with supervise.StopRequests() as stop:
        stop.check()  # nothing yet
        os.kill(os.getpid(), signal.SIGINT)  # no KeyboardInterrupt here
        with pytest.raises(supervise.Interrupted, match=r"^interrupted by SIGINT \(Ctrl-C\)$"):
            stop.check()
    assert signal.getsignal(signal.SIGINT) is before
    with supervise.StopRequests() as stop:
        os.kill(os.getpid(), signal.SIGTERM)
        with pytest.raises(supervise.Interrupted, match=r"^interrupted by SIGTERM$"):
            stop.check()


def test_signals_wait_until_the_deferred_block_is_done():
    seen = []
    old = signal.signal(signal.SIGINT, lambda signum, frame: seen.append(signum))
    try:
        with supervise.signals_deferred():
            os.kill(os.getpid(), signal.SIGINT)
            assert seen == []  # pending, not delivered
        assert seen == [signal.SIGINT]
    finally:
        signal.signal(signal.SIGINT, old)


def test_the_simulator_counts_as_hung_after_twice_its_deadline_and_the_grace():
    spec = RunSpec("s.yaml", "vg", 1, "o", deadline_ms=400)
    assert supervise.hang_after_s(spec) == pytest.approx(0.8 + supervise.HANG_GRACE_S)
