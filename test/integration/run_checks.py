"""Checks shared by the runner and fault-injection tests (test_runner.py, test_faults.py):
whether a pid still lives, and that a run left no process behind."""

from __future__ import annotations

from navbench.experiments import processes
from navbench.experiments.spec import PROCESSES


def alive(pid: int) -> bool:
    """True when pid is a live (non-zombie) process."""
    return processes.process_state(pid) not in ("", "Z")


def assert_nothing_left(manifest: dict) -> None:
    """Every process of the run is recorded, the runner found none left, and none lives."""
    assert manifest["leftover_pids"] == []
    pids = [p["pid"] for p in manifest["processes"].values()]
    assert len(pids) == len(PROCESSES)
    assert [pid for pid in pids if alive(pid)] == []
