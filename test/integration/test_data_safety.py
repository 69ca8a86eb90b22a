"""Data safety of the run log (issue 8, section 5): navbench-record, as a run starts it,
keeps what it was sent on disk within a second (it flushes every 50 ms), and a recorder
killed with SIGKILL leaves a log that reads up to the cut, with a warning instead of an
error."""

from __future__ import annotations

import os
import signal
import struct
import subprocess
import sys
import threading
import time
import warnings
from pathlib import Path

import pytest
from navbench.analysis import logs
from navbench.experiments import processes, session

CHANNEL = "DATA_SAFETY_SEQ"


def _start_recorder(log_path: Path, group: processes.ProcessGroup) -> subprocess.Popen:
    proc = group.start(session.RECORDER, session.recorder_argv(log_path, lockstep=False))
    session.wait_for_recorder(log_path, proc)
    return proc.popen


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
    with processes.ProcessGroup(tmp_path) as group:
        logger = _start_recorder(log_path, group)
        lc = lcm.LCM()
        for i in range(200):
            lc.publish(CHANNEL, struct.pack(">q", i))
            # paced like a run's traffic: this is about flushing, not about UDP bursts
            time.sleep(0.002)
        # The recorder keeps running: only its periodic flush can have put these on disk.
        deadline = time.monotonic() + 1.0
        seen = []
        while time.monotonic() < deadline:
            seen = _sequence(log_path)
            if len(seen) == 200:
                break
            time.sleep(0.02)
        assert seen == list(range(200))
        assert logger.poll() is None


def test_sigkill_of_the_recorder_leaves_a_log_readable_up_to_the_cut(private_bus, tmp_path):
    import lcm

    log_path = tmp_path / "run.lcmlog"
    group = processes.ProcessGroup(tmp_path)
    logger = _start_recorder(log_path, group)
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
        group.stop_all()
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


# -- full and read-only disks ------------------------------------------------------------
# A run's output directory on a small or read-only tmpfs, mounted in a private mount
# namespace (root, or a user namespace where that is allowed): the mount and everything on
# it vanish with the subprocess, which reports what it saw as JSON on a path outside.

RUN_IN_MOUNT = r"""
import json, sys, warnings
from pathlib import Path
from navbench.analysis import logs
from navbench.experiments import prepare, runner, session
from navbench.experiments.manifest import MANIFEST
from navbench.experiments.spec import RunSpec, SpecError
out, result_path, min_free = Path(sys.argv[1]), Path(sys.argv[2]), int(sys.argv[3])
prepare.MIN_FREE_BYTES = min_free
spec = RunSpec(sys.argv[4], "tbbes", 1, out / "run")
try:
    result = runner.run_one(spec, quiet=True)
except SpecError as error:
    report = {"run_error": str(error), "files": sorted(p.name for p in out.rglob("*"))}
else:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        log = logs.read_log(out / "run" / session.LOG_NAME, ["SIM_TRUTH"])
    report = {"ok": result.ok, "reason": result.reason, "manifest": result.manifest,
              "frames": [m.frame_number for m in log.channel("SIM_TRUTH")],
              "manifest_on_disk": (out / "run" / MANIFEST).exists()}
result_path.write_text(json.dumps(report, default=str))
"""
SCENARIO = Path(__file__).resolve().parents[2] / "scenarios" / "demo" / "simple_scene1.yaml"


def _mount_prefix(mount_dir: Path, options: str):
    """argv that runs a command with a tmpfs at `mount_dir`, or None where no mount
    namespace can be made."""
    script = f'mount -t tmpfs -o {options} navbench-test "{mount_dir}" && exec "$@"'
    for unshare in (["unshare", "-m", "--propagation", "private"], ["unshare", "-rm"]):
        probe = subprocess.run(
            [*unshare, "sh", "-c", script, "sh", "true"], capture_output=True, check=False
        )
        if probe.returncode == 0:
            return [*unshare, "sh", "-c", script, "sh"]
    return None


def _run_on_tmpfs(tmp_path: Path, options: str, min_free_bytes: int) -> dict:
    mount_dir = tmp_path / "mnt"
    mount_dir.mkdir()
    prefix = _mount_prefix(mount_dir, options)
    if prefix is None:
        pytest.skip("no mount namespace here (needs root or user namespaces)")
    script = tmp_path / "run_in_mount.py"
    script.write_text(RUN_IN_MOUNT)
    result_path = tmp_path / "result.json"
    proc = subprocess.run(
        [
            *prefix,
            sys.executable,
            str(script),
            str(mount_dir),
            str(result_path),
            str(min_free_bytes),
            str(SCENARIO),
        ],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    import json

    return json.loads(result_path.read_text())


def test_a_read_only_output_path_fails_before_any_process(private_bus, tmp_path):
    report = _run_on_tmpfs(tmp_path, "ro,size=8m", 0)
    assert "cannot be written" in report["run_error"], report
    assert "Read-only file system" in report["run_error"], report
    assert report["files"] == []


def test_too_little_free_space_fails_before_any_process(private_bus, tmp_path):
    report = _run_on_tmpfs(tmp_path, "size=8m", 200 * 1024 * 1024)
    assert report["run_error"].startswith("only 7 MB free") or report["run_error"].startswith(
        "only 8 MB free"
    ), report
    assert "a run needs 200 MB" in report["run_error"]
    # the write probe was the only thing written, and it is gone again
    assert report["files"] == ["run"]


def test_a_disk_that_fills_during_the_run_fails_it_cleanly(private_bus, tmp_path):
    """The run's log (1.4 MB for this scenario) outgrows a 512 kB disk: the run fails,
    naming the full disk, leaves no process, and the log that did fit reads as a prefix of
    the frames."""
    report = _run_on_tmpfs(tmp_path, "size=512k", 0)
    assert report["ok"] is False, report
    first_line = report["reason"].splitlines()[0]
    # The recorder exits 1 when a write fails; its stderr file is on the full disk too, so
    # the runner's own check of the disk names the cause.
    assert report["manifest"]["failed_process"] == "recorder", report
    assert "is full" in first_line and "No space left on device" in first_line, report
    assert report["manifest_on_disk"]  # the "running" manifest of the start, at least
    assert report["manifest"]["status"] == "failed"
    assert report["manifest"]["leftover_pids"] == []
    frames = report["frames"]
    assert frames and frames == list(range(len(frames)))
