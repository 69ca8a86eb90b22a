"""A run directory is run by one process at a time (runner.exclusive): a second attempt
waits for the first, fails with a clear line if it does not end, and gets the directory as
soon as the first attempt's process dies, however it dies."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from navbench.experiments import runner
from navbench.experiments.spec import SpecError

HOLDER = """
import fcntl, sys, time
handle = open(sys.argv[1], "a")
fcntl.flock(handle, fcntl.LOCK_EX)
print("held", flush=True)
time.sleep(60)
"""


def test_a_second_attempt_waits_fails_clearly_then_gets_the_directory(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    holder = subprocess.Popen(
        [sys.executable, "-c", HOLDER, str(out / runner.LOCK_NAME)],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(SpecError, match="is being run by another process"):
            with runner.exclusive(out, wait_s=0.3):
                pytest.fail("entered a directory another process holds")
    finally:
        holder.kill()  # SIGKILL: no chance to unlock; the kernel releases the lock
        holder.wait()
    entered = False
    with runner.exclusive(out, wait_s=5.0):
        entered = True
    assert entered


def test_an_unmakeable_directory_is_left_to_the_preflight(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with runner.exclusive(blocker / "run", wait_s=0.1):
        pass  # no lock, no error: prepare.preflight names the cause


def test_a_run_abandoned_by_its_worker_gets_a_failed_manifest(tmp_path):
    from navbench.experiments import manifest
    from navbench.experiments.spec import RunSpec

    out = tmp_path / "run"
    out.mkdir()
    spec = RunSpec(tmp_path / "s.yaml", "vg", 1, out)
    (out / manifest.MANIFEST).write_text(json.dumps({"status": "running", "reason": ""}))
    runner.mark_abandoned(spec, "the dask worker running it failed: KilledWorker: ...")
    record = json.loads((out / manifest.MANIFEST).read_text())
    assert record["status"] == "failed"
    assert record["reason"].startswith("the dask worker running it failed")
    assert record["ended"]
    # a finished run is never touched
    (out / manifest.MANIFEST).write_text(json.dumps({"status": "ok", "reason": ""}))
    runner.mark_abandoned(spec, "lost")
    assert json.loads((out / manifest.MANIFEST).read_text())["status"] == "ok"
