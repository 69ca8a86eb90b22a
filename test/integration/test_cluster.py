"""`matrix --scheduler ADDR` on a real dask cluster (issue 17 item 2): a `dask scheduler`
and two `dask worker` processes started as an operator would, each in its own process tree
(session), all inside this test's private namespace and on its loopback. One worker is
killed (SIGKILL to its whole tree: nanny, worker and the run it holds) while both are busy.
Its run is re-run on the other worker or reported failed; nothing of it is left running;
no manifest stays "running"; a second `matrix` call finishes whatever is missing.

Bounded: every wait has a limit, and every process started here is killed at the end."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from navbench import paths
from navbench.experiments.manifest import MANIFEST
from run_checks import alive

TINY = paths.repo_root() / "scenarios" / "e2e" / "three_tasks.yaml"
DASK = Path(sys.executable).parent / "dask"
KEYS = [f"three_tasks/{st}/seed{seed}" for st in ("vg", "tbb") for seed in (1, 2)]
START_S = 120.0  # the scheduler and both workers are up
BUSY_S = 300.0  # both workers hold a run
MATRIX_S = 900.0  # one whole matrix call


def _start(argv, log: Path) -> subprocess.Popen:
    """A process in its own session (process tree), as an operator's shell would start it."""
    return subprocess.Popen(
        [str(a) for a in argv],
        stdin=subprocess.DEVNULL,
        stdout=log.open("w"),
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )


def _stop(proc: subprocess.Popen) -> None:
    """SIGTERM to the process's whole session, then SIGKILL after a grace."""
    for sig, grace in ((signal.SIGTERM, 20.0), (signal.SIGKILL, 10.0)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(grace)
        except subprocess.TimeoutExpired:
            continue
        if not _group_alive(proc.pid):
            return


def _group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


def _wait_for(what: str, limit_s: float, check):
    deadline = time.monotonic() + limit_s
    while time.monotonic() < deadline:
        value = check()
        if value:
            return value
        time.sleep(0.2)
    pytest.fail(f"timed out after {limit_s:.0f} s waiting for {what}")


def _statuses(out: Path) -> dict:
    found = {}
    for key in KEYS:
        path = out / key / MANIFEST
        try:
            found[key] = json.loads(path.read_text()).get("status")
        except (OSError, ValueError):
            continue
    return found


def _two_running(out: Path) -> dict:
    """The statuses once two runs are "running" (each worker holds one), else {}."""
    statuses = _statuses(out)
    return statuses if list(statuses.values()).count("running") >= 2 else {}


def _matrix(address: str, out: Path) -> subprocess.Popen:
    argv = [sys.executable, "-m", "navbench", "matrix", "--scheduler", address]
    argv += ["--scenarios", str(TINY), "--strategies", "vg,tbb", "--seeds", "1,2"]
    argv += ["--out", str(out), "--no-tables", "--quiet"]
    return subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _processes_of_runs(root: Path, dask_groups) -> list:
    """Every live process of a run under `root`, in any namespace (other tests may run on
    this machine): a runner names its run directory on its command line, and a node writes
    its stderr into it. The dask processes (`dask_groups`, their log files are there too)
    are not runs."""
    left = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            text = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
            outputs = [os.readlink(entry / "fd" / str(fd)) for fd in (1, 2)]
            group = os.getpgid(int(entry.name))
        except OSError:
            continue  # gone meanwhile, or not ours to look at
        runner = " run-child " in text and str(root) in text
        node = group not in dask_groups and any(o.startswith(str(root)) for o in outputs)
        if (runner or node) and alive(int(entry.name)):
            left.append(f"{entry.name}: {text[:160]}")
    return left


@pytest.fixture
def cluster(private_bus, tmp_path):
    if not DASK.exists():
        pytest.skip(f"{DASK} is not installed (./navbench setup installs dask)")
    scheduler_file = tmp_path / "scheduler.json"
    procs = {}
    try:
        procs["scheduler"] = _start(
            [DASK, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard"]
            + ["--scheduler-file", scheduler_file],
            tmp_path / "scheduler.log",
        )
        for name in ("w1", "w2"):
            procs[name] = _start(
                [DASK, "worker", "--scheduler-file", scheduler_file, "--name", name]
                + ["--nworkers", "1", "--nthreads", "1", "--host", "127.0.0.1"]
                + ["--no-dashboard", "--death-timeout", "60"]
                + ["--local-directory", tmp_path / f"{name}-scratch"],
                tmp_path / f"{name}.log",
            )
        address = _wait_for(
            "the scheduler file",
            START_S,
            lambda: scheduler_file.exists()
            and json.loads(scheduler_file.read_text() or "{}").get("address"),
        )
        from dask.distributed import Client

        with Client(address, timeout=START_S) as client:
            client.wait_for_workers(2, timeout=START_S)
        yield address, procs
    finally:
        for proc in procs.values():
            _stop(proc)


def test_a_killed_worker_loses_no_run_and_leaves_nothing_running(cluster, tmp_path):
    address, procs = cluster
    out = tmp_path / "matrix"
    first = _matrix(address, out)
    try:
        busy = _wait_for("both workers to hold a run", BUSY_S, lambda: _two_running(out))
        victim = procs["w1"]
        os.killpg(victim.pid, signal.SIGKILL)  # the nanny, the worker, its run's runner
        victim.wait(30)
        stdout, stderr = first.communicate(timeout=MATRIX_S)
    finally:
        if first.poll() is None:
            first.kill()
            first.communicate()
    running_then = sorted(k for k, s in busy.items() if s == "running")
    assert not _group_alive(victim.pid), "a process of the killed worker's tree lives on"
    # re-run on w2 (exit 0) or reported failed (exit 3), never lost and never a crash
    assert first.returncode in (0, 3), stderr
    ended = _statuses(out)
    assert sorted(ended) == sorted(KEYS), stderr
    for key, status in ended.items():
        assert status in ("ok", "failed"), (key, status, stderr)
    for line in stderr.splitlines():
        if line.strip().startswith("FAILED"):
            assert "dask worker running it failed" in line or "lost" in line, line
    if first.returncode == 0:
        assert set(ended.values()) == {"ok"}
    # nothing of any run is left: not the killed one, not the re-run
    dask_groups = {procs["scheduler"].pid, procs["w2"].pid}
    assert _processes_of_runs(tmp_path, dask_groups) == []
    for key in running_then:
        record = json.loads((out / key / MANIFEST).read_text())
        assert [pid for pid in (p["pid"] for p in record["processes"].values()) if alive(pid)] == []

    # a second call, on the surviving worker, finishes what is missing and redoes nothing
    ok_before = [k for k, s in ended.items() if s == "ok"]
    second = _matrix(address, out)
    stdout, stderr = second.communicate(timeout=MATRIX_S)
    assert second.returncode == 0, stderr
    assert f"{len(KEYS)} ok ({len(ok_before)} already finished, skipped), 0 failed" in stderr
    assert set(_statuses(out).values()) == {"ok"}
    assert _processes_of_runs(tmp_path, dask_groups) == []
