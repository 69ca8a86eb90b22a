"""Data safety of the run log (issue 8, section 5): the real lcm-logger, as a run starts it
(--flush-interval=1 ms), keeps what it was sent on disk within a second, and a logger killed
with SIGKILL leaves a log that reads up to the cut, with a warning instead of an error."""

from __future__ import annotations

import os
import signal
import struct
import subprocess
import threading
import time
import warnings
from pathlib import Path

import pytest

from navbench import bus, logs, session

CHANNEL = "DATA_SAFETY_SEQ"


def _start_logger(log_path: Path, out_dir: Path) -> subprocess.Popen:
    err = open(out_dir / "logger.stderr", "w")
    proc = subprocess.Popen([str(bus.lcm_bin_dir() / "lcm-logger"), "--quiet", "--force",
                             "--lcm-url", session.LOGGER_URL, "--flush-interval=1",
                             "--channel", f"({CHANNEL}|NAVBENCH_PROBE)", str(log_path)],
                            stderr=err, stdout=subprocess.DEVNULL, start_new_session=True)
    err.close()
    session.wait_for_logger(log_path)
    return proc


def _sequence(log_path: Path):
    """The sequence numbers in the log, up to the first incomplete event (a live or cut log
    can end inside one)."""
    out = []
    for channel, _t, data in logs.iter_events(log_path):
        if channel != CHANNEL:
            continue
        if len(data) < 8:
            break
        out.append(struct.unpack(">q", data[:8])[0])
    return out


def test_everything_published_is_on_disk_within_one_second(private_bus, tmp_path):
    import lcm

    log_path = tmp_path / "run.lcmlog"
    logger = _start_logger(log_path, tmp_path)
    try:
        lc = lcm.LCM()
        for i in range(200):
            lc.publish(CHANNEL, struct.pack(">q", i))
            # paced like a run's traffic: this is about flushing, not about UDP bursts
            time.sleep(0.002)
        # The logger keeps running: only its periodic flush can have put these on disk.
        deadline = time.monotonic() + 1.0
        seen = []
        while time.monotonic() < deadline:
            seen = _sequence(log_path)
            if len(seen) == 200:
                break
            time.sleep(0.02)
        assert seen == list(range(200))
        assert logger.poll() is None
    finally:
        logger.terminate()
        logger.wait(timeout=10)


def test_sigkill_of_the_logger_leaves_a_log_readable_up_to_the_cut(private_bus, tmp_path):
    import lcm

    log_path = tmp_path / "run.lcmlog"
    logger = _start_logger(log_path, tmp_path)
    published = []  # (monotonic time, sequence number)
    stop = threading.Event()

    def publish():
        lc = lcm.LCM()
        i = 0
        while not stop.is_set():
            lc.publish(CHANNEL, struct.pack(">q", i) + bytes(200))
            published.append((time.monotonic(), i))
            i += 1
            time.sleep(0.002)

    thread = threading.Thread(target=publish)
    thread.start()
    try:
        time.sleep(1.5)
        killed_at = time.monotonic()
        os.killpg(logger.pid, signal.SIGKILL)  # a power-cut-style end: no flush, no close
        logger.wait(timeout=10)
    finally:
        stop.set()
        thread.join()
    assert logger.returncode == -signal.SIGKILL

    with warnings.catch_warnings(record=True):
        warnings.simplefilter("always")
        seen = _sequence(log_path)
    # What is there is an unbroken prefix of what was sent ...
    assert seen == list(range(len(seen)))
    # ... and it reaches at least everything sent more than one second before the kill.
    sent_before = [i for t, i in published if t <= killed_at - 1.0]
    assert sent_before, "the publisher did not run long enough"
    assert len(seen) > max(sent_before)

    # A cut inside an event (the kernel wrote half a buffer) reads up to the cut, warns and
    # records the problem instead of raising.
    size = log_path.stat().st_size
    with open(log_path, "r+b") as fh:
        fh.truncate(size - 7)
    with pytest.warns(UserWarning):
        log = logs.read_log(log_path)
    assert log.problems
    # The test channel is no contract type, so read_log skips it; the raw events give the prefix.
    with warnings.catch_warnings(record=True):
        warnings.simplefilter("always")
        cut = _sequence(log_path)
    assert cut == list(range(len(cut))) and len(seen) - 1 <= len(cut) <= len(seen)
