"""Supervised process groups: named processes on one bus, each in its own process group,
watched and always stopped together (SIGINT, a grace period, then SIGKILL to the whole
group), so no process is left behind."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence

from navbench.experiments.bus import RUN_LCM_URL


class ProcessFailure(RuntimeError):
    """A supervised process failed; the message names it and quotes its stderr."""


class MeteredPopen(subprocess.Popen):
    """A Popen that reaps its child with wait4 and keeps the child's own CPU time (user +
    system, s) in `cpu_s`: the per-process profile of a run (docs/performance.md). The
    child is the node itself (setpriv execs it, keeping the pid)."""

    cpu_s: Optional[float] = None

    def _wait4(self, pid: int, flags: int):
        reaped, status, usage = os.wait4(pid, flags)
        if reaped == self.pid:
            self.cpu_s = usage.ru_utime + usage.ru_stime
        return reaped, status

    # Popen reaps in these two places (poll and wait); both go through wait4 here.
    def _internal_poll(self, _deadstate=None, **_unused):
        return super()._internal_poll(_deadstate=_deadstate, _waitpid=self._wait4)

    def _try_wait(self, wait_flags):
        try:
            return self._wait4(self.pid, wait_flags)
        except ChildProcessError:
            return self.pid, 0


@dataclass
class Supervised:
    name: str
    argv: List[str]
    popen: subprocess.Popen
    stderr_path: Path
    started_at: float = field(default_factory=time.monotonic)

    def tail(self, lines: int = 15) -> str:
        try:
            text = self.stderr_path.read_text(errors="replace")
        except OSError:
            return ""
        return "\n".join(text.splitlines()[-lines:])


def process_stat(pid: int) -> Optional[List[str]]:
    """The fields of /proc/PID/stat after the command name (state first, then ppid, pgrp,
    ...), or None when the process is gone. The name is skipped by its closing parenthesis:
    it may contain spaces."""
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii", errors="replace") as stat:
            return stat.read().rsplit(")", 1)[1].split()
    except (OSError, IndexError):
        return None


def process_state(pid: int) -> str:
    """ps's state letter of a process ("" when it is gone; "Z" for a zombie)."""
    fields = process_stat(pid)
    return fields[0] if fields else ""


# Every supervised process gets SIGTERM from the kernel if its supervisor dies (setpriv
# sets the parent-death signal, then execs the command, keeping its pid): a runner killed
# by anything, SIGKILL included, leaves no process of its run behind. Nodes take SIGTERM as
# a request to stop cleanly.
_PARENT_DEATH_PREFIX = ["setpriv", "--pdeathsig", "TERM"] if shutil.which("setpriv") else []


class ProcessGroup:
    """Named processes on one bus, each in its own process group, stopped together.

    Use as a context manager: leaving the block stops whatever still runs.
    """

    def __init__(
        self, log_dir: Path, env: Optional[Dict[str, str]] = None, lcm_url: str = RUN_LCM_URL
    ):
        self.log_dir = Path(log_dir)
        self.log_dir.mkdir(parents=True, exist_ok=True)
        self.env = dict(os.environ if env is None else env)
        self.env["LCM_DEFAULT_URL"] = lcm_url
        self.procs: Dict[str, Supervised] = {}

    def __enter__(self) -> "ProcessGroup":
        return self

    def __exit__(self, *exc) -> None:
        self.stop_all()

    def start(self, name: str, argv: Sequence[str], stdout=None) -> Supervised:
        if name in self.procs:
            raise ValueError(f"process name '{name}' already used in this group")
        stderr_path = self.log_dir / f"{name}.stderr"
        with open(stderr_path, "wb") as stderr:
            popen = MeteredPopen(
                [*_PARENT_DEATH_PREFIX, *argv],
                stdin=subprocess.DEVNULL,
                stdout=stdout if stdout is not None else stderr,
                stderr=stderr,
                env=self.env,
                start_new_session=True,  # its own process group: we can signal all of it
            )
        proc = Supervised(name, list(argv), popen, stderr_path)
        self.procs[name] = proc
        return proc

    def failed(self) -> List[Supervised]:
        """Processes that have exited with a non-zero status."""
        return [p for p in self.procs.values() if p.popen.poll() not in (None, 0)]

    def wait(self, name: str, timeout_s: float, watch: Sequence[str] = ()) -> int:
        """Waits for `name` to exit; raises ProcessFailure if it or a watched one fails."""
        proc = self.procs[name]
        deadline = time.monotonic() + timeout_s
        while True:
            code = proc.popen.poll()
            if code is not None:
                return code
            for other in watch:
                other_code = self.procs[other].popen.poll()
                if other_code not in (None, 0):
                    # A watched process may only be reacting to the main one failing
                    # (participants leave when the simulator announces FAILED): give the
                    # main one a moment, and name it if it failed too.
                    try:
                        code = proc.popen.wait(timeout=2.0)
                    except subprocess.TimeoutExpired:
                        code = None
                    if code not in (None, 0):
                        raise ProcessFailure(self.describe_failure(proc, code))
                    raise ProcessFailure(self.describe_failure(self.procs[other], other_code))
            if time.monotonic() > deadline:
                raise ProcessFailure(f"{name} did not finish within {timeout_s:.0f} s")
            time.sleep(0.02)

    @staticmethod
    def describe_failure(proc: Supervised, code: int) -> str:
        how = f"was killed by signal {-code}" if code < 0 else f"exited with status {code}"
        tail = proc.tail()
        return f"{proc.name} {how}" + (f"; last lines of its stderr:\n{tail}" if tail else "")

    def stop(self, name: str, grace_s: float = 3.0) -> Optional[int]:
        return self._stop([self.procs[name]], grace_s)[name]

    def stop_all(self, grace_s: float = 3.0) -> Dict[str, Optional[int]]:
        return self._stop(list(self.procs.values()), grace_s)

    def _stop(self, procs: List[Supervised], grace_s: float) -> Dict[str, Optional[int]]:
        for proc in procs:
            if proc.popen.poll() is None:
                _signal_group(proc.popen.pid, signal.SIGINT)
        deadline = time.monotonic() + grace_s
        for proc in procs:
            try:
                proc.popen.wait(timeout=max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                pass
        for proc in procs:
            # SIGKILL the whole group even after the leader exited: a child it left
            # behind (e.g. a wrapper's real binary) must not outlive the run.
            _signal_group(proc.popen.pid, signal.SIGKILL)
            try:
                proc.popen.wait(timeout=5)
            except subprocess.TimeoutExpired:
                pass
        return {p.name: p.popen.returncode for p in procs}

    def leftovers(self) -> List[int]:
        """PIDs still alive in any of this group's process groups (should be empty)."""
        alive = []
        pgids = {p.popen.pid for p in self.procs.values()}
        for entry in os.listdir("/proc"):
            if not entry.isdigit():
                continue
            fields = process_stat(int(entry))
            if fields is None:
                continue
            state, pgid = fields[0], int(fields[2])
            if pgid in pgids and state != "Z":
                alive.append(int(entry))
        return alive


def _signal_group(pgid: int, sig: int) -> None:
    try:
        os.killpg(pgid, sig)
    except (ProcessLookupError, PermissionError):
        pass
