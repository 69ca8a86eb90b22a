"""During a run: the runner's watch over its processes, and Ctrl-C safety.

The simulator watches every participant (its lockstep deadline), the recorder among them;
the runner watches the simulator: it must exit, or keep the log growing. SIGINT and SIGTERM
never raise inside the runner: they set a flag (StopRequests) that the loops check, and
they are held back while the manifest is written (signals_deferred).
"""

from __future__ import annotations

import contextlib
import os
import re
import signal
import subprocess
import threading
import time
from pathlib import Path
from typing import Dict, Optional

from navbench.experiments import blame, processes, session
from navbench.experiments.blame import RunFailure
from navbench.experiments.faults import FaultTrigger
from navbench.experiments.spec import PARTICIPANTS, RunSpec


class Interrupted(Exception):
    """SIGINT (Ctrl-C) or SIGTERM reached the runner."""


@contextlib.contextmanager
def signals_deferred():
    """SIGINT and SIGTERM wait until the block is done, then act as usual (the handlers in
    force before the block get them): the manifest is never left half-made by a Ctrl-C.

    Python handlers that only take note, not a blocked signal mask: another thread of the
    process (dask's, LCM's) could take a process-directed signal that this thread blocks,
    and Python would still run the handler here, inside the block."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    noted = []
    old = {
        sig: signal.signal(sig, lambda signum, _frame: noted.append(signum))
        for sig in (signal.SIGINT, signal.SIGTERM)
    }
    try:
        yield
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)
        for signum in noted:
            signal.raise_signal(signum)


class StopRequests:
    """SIGINT and SIGTERM set a flag instead of raising at a random bytecode: the runner
    checks it between steps, so it is never interrupted between starting a process and
    recording it, and always gets to stop everything and write the manifest."""

    def __init__(self):
        self.signum: Optional[int] = None
        self._old: Dict[int, object] = {}

    def __enter__(self) -> "StopRequests":
        # Signal handlers can only be set from the main thread; elsewhere (a thread of
        # some caller) KeyboardInterrupt is caught instead.
        if threading.current_thread() is threading.main_thread():
            for signum in (signal.SIGINT, signal.SIGTERM):
                self._old[signum] = signal.signal(signum, self._on_signal)
        return self

    def _on_signal(self, signum, _frame) -> None:
        self.signum = signum

    def check(self) -> None:
        if self.signum is not None:
            raise Interrupted(
                f"interrupted by {signal.Signals(self.signum).name}"
                + (" (Ctrl-C)" if self.signum == signal.SIGINT else "")
            )

    def __exit__(self, *exc) -> None:
        for signum, old in self._old.items():
            signal.signal(signum, old)


# The runner's own watchdog on the simulator, the one process nobody else watches: the
# simulator is silent for at most its lockstep deadline (waiting for SYNCs, the recorder's
# among them) before it fails by itself. A log that does not grow for twice that plus this
# grace means the simulator is hung.
HANG_GRACE_S = 5.0


def hang_after_s(spec: RunSpec) -> float:
    return 2 * spec.deadline_ms / 1000.0 + HANG_GRACE_S


def _participant_failure(
    group: processes.ProcessGroup, proc: processes.Supervised, code: int
) -> RunFailure:
    """`proc` (not the simulator) ended while the simulator still ran: who is to blame."""
    sim = group.procs["sim"]
    if code < 0:
        # Killed by a signal (a crash, the OOM killer, an injected fault): no node reacts
        # to the simulator's failure that way, it exits with a status. The first to die is
        # blamed, even if the simulator fails right after it.
        return blame.describe(proc, code)
    # An exit status may be a reaction to the simulator failing (a participant leaves on
    # its FAILED, the coach says the scenario is incomplete) or to it going silent: give
    # the simulator a moment, and blame it if it failed too.
    try:
        sim_code = sim.popen.wait(timeout=2.0)
    except subprocess.TimeoutExpired:
        sim_code = None
    if sim_code not in (None, 0):
        return blame.blame_sim(group, sim_code)
    if sim_code is None and proc.name != session.RECORDER and code == blame.PARTICIPANT_SIM_GONE:
        waited = re.search(r"no frame from the simulator for (\d+) ms", proc.tail())
        return blame.sim_hung(
            group,
            (
                f"no SIM_TRUTH frame for {waited.group(1)} ms ({proc.name} stopped "
                f"waiting and left with status {code}) and the simulator did not exit"
                if waited
                else f"{proc.name} left with status {code}: " f"{blame.telling_line(proc.tail())}"
            ),
        )
    return blame.describe(proc, code)


def supervise(
    group: processes.ProcessGroup,
    spec: RunSpec,
    stop: StopRequests,
    trigger: Optional[FaultTrigger],
    log_path: Path,
) -> None:
    """Returns when the simulator has exited 0; raises RunFailure naming the process to
    blame, or Interrupted.

    The simulator watches every participant (lockstep deadline), the recorder among them;
    the runner watches the simulator: it must exit, or keep the log growing.
    """
    sim = group.procs["sim"]
    watched = [p for n, p in group.procs.items() if n != "sim"]
    deadline = time.monotonic() + spec.timeout_s
    hang_s = hang_after_s(spec)
    last_size, last_growth = -1, time.monotonic()
    while True:
        stop.check()
        code = sim.popen.poll()
        if code is not None:
            if code != 0:
                raise blame.blame_sim(group, code)
            return
        for proc in watched:
            other = proc.popen.poll()
            # A participant exits 0 only once the simulator says STOPPING; the recorder
            # never leaves by itself.
            if other is not None and (other != 0 or proc.name == session.RECORDER):
                raise _participant_failure(group, proc, other)
        now = time.monotonic()
        try:
            size = log_path.stat().st_size
        except OSError:
            size = -1
        if size != last_size:
            last_size, last_growth = size, now
        elif now - last_growth > hang_s:
            raise blame.sim_hung(
                group,
                f"the log did not grow for {hang_s:.1f} s (twice the "
                f"{spec.deadline_ms} ms lockstep deadline plus "
                f"{HANG_GRACE_S:.0f} s) and the simulator did not exit",
            )
        if now > deadline:
            raise RunFailure(
                f"the run did not finish within {spec.timeout_s:.0f} s of wall "
                f"time (timeout_s); it was stopped at that point",
                cause="timeout",
                detected_by="runner",
            )
        if trigger is not None:
            trigger.wait(0.02)
        else:
            time.sleep(0.02)


def wait_participants_left(
    group: processes.ProcessGroup, stop: StopRequests, timeout_s: float = 20.0
) -> None:
    """The simulator has stopped; the participants leave on its STOPPING. Raises
    RunFailure for one that does not leave, or leaves with a non-zero status."""
    leave_by = time.monotonic() + timeout_s
    for name in PARTICIPANTS:
        proc = group.procs[name]
        while proc.popen.poll() is None and time.monotonic() < leave_by:
            stop.check()
            time.sleep(0.02)
        code = proc.popen.poll()
        if code is None:
            raise RunFailure(
                f"{name} did not exit within {timeout_s:.0f} s after the " f"simulator stopped",
                name,
                proc.tail(),
                "hung",
                "runner",
            )
        if code != 0:
            raise blame.describe(proc, code)


def continue_stopped(group: processes.ProcessGroup) -> None:
    """A stopped process (SIGSTOP, Ctrl-Z) would sit on the SIGINT of stop_all until the
    SIGKILL; continued first, it handles the SIGINT and closes its files (the recorder its
    log)."""
    for proc in group.procs.values():
        if proc.popen.poll() is None and processes.process_state(proc.popen.pid) in ("T", "t"):
            try:
                os.killpg(proc.popen.pid, signal.SIGCONT)
            except (ProcessLookupError, PermissionError):
                pass
