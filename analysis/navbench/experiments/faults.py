"""Fault injection (tests only): RunSpec.fault = "kill:PROCESS@FRAME" SIGKILLs the process
group of PROCESS once the run reaches SIM_TRUTH frame FRAME, "stop:PROCESS@FRAME" SIGSTOPs
it (so that it misses its lockstep deadline); PROCESS may be the runner itself
(docs/reliability.md, "Fault injection")."""

from __future__ import annotations

import os
import re
import signal
import struct
import time
from dataclasses import dataclass
from typing import Optional

from navbench.experiments import bus, processes
from navbench.experiments.spec import PROCESSES, SpecError

FAULT_SIGNALS = {"kill": signal.SIGKILL, "stop": signal.SIGSTOP}
# A fault may also hit the runner itself (kill:runner@FRAME): the run's processes then get
# SIGTERM from the kernel (ProcessGroup's parent-death signal), and run_isolated, the
# runner's own parent, finishes the manifest it left at "running".
RUNNER = "runner"
# The fault trigger's lockstep participant name (only in a run with a fault).
FAULT_PARTICIPANT = "fault-trigger"


@dataclass(frozen=True)
class Fault:
    action: str  # "kill" or "stop"
    process: str
    frame: int


def parse_fault(text: Optional[str]) -> Optional[Fault]:
    """RunSpec.fault -> Fault; SpecError on anything but ACTION:PROCESS@FRAME."""
    if text is None:
        return None
    match = re.fullmatch(r"(kill|stop):([a-z-]+)@(\d+)", text.strip())
    if not match:
        raise SpecError(
            f"fault '{text}' is not ACTION:PROCESS@FRAME with ACTION kill or "
            f"stop (e.g. kill:planner-blue@120)"
        )
    action, process, frame = match.group(1), match.group(2), int(match.group(3))
    if process not in (*PROCESSES, RUNNER):
        raise SpecError(
            f"fault '{text}': unknown process '{process}' "
            f"(known: {', '.join((*PROCESSES, RUNNER))})"
        )
    return Fault(action, process, frame)


class FaultTrigger:
    """Applies a RunSpec.fault at SIM_TRUTH frame `fault.frame`, exactly there: the trigger
    is a lockstep participant of the faulted run (FAULT_PARTICIPANT), so the simulator
    cannot run past the frame before the fault is applied, however slow this process is.
    It keeps syncing after the fault, so the only failure the run sees is the fault's."""

    def __init__(self, fault: Fault, group: processes.ProcessGroup):
        import lcm

        from navbench.analysis import messages

        self.fault = fault
        self.group = group
        self.applied_at: Optional[int] = None
        self.started = False
        self.last_ready = 0.0
        self.nb = messages.nbmsg
        self.lc = lcm.LCM(group.env["LCM_DEFAULT_URL"])
        self.out = bus.Publisher(self.lc, group.env.get(bus.ENV_UPLINK, ""))
        self.subscription = self.lc.subscribe("SIM_TRUTH", self._on_truth)
        self.subscription.set_queue_capacity(0)

    def _on_truth(self, _channel: str, data: bytes) -> None:
        if len(data) < 24:
            return
        utime, frame = struct.unpack_from(">qq", data, 8)
        self.started = True
        if self.applied_at is None and frame >= self.fault.frame:
            self.applied_at = frame
            if self.fault.process == RUNNER:
                os.kill(os.getpid(), FAULT_SIGNALS[self.fault.action])
            target = self.group.procs[self.fault.process]
            try:
                os.killpg(target.popen.pid, FAULT_SIGNALS[self.fault.action])
            except ProcessLookupError:
                pass
        sync = self.nb.sync_t()
        sync.utime, sync.frame_number, sync.participant = utime, frame, FAULT_PARTICIPANT
        self.out.publish("SYNC", sync.encode())

    def wait(self, timeout_s: float) -> None:
        """Handles every frame queued (announcing READY until the first one)."""
        if not self.started and time.monotonic() - self.last_ready > 0.1:
            ready = self.nb.process_status_t()
            ready.participant, ready.state = FAULT_PARTICIPANT, ready.STATE_READY
            ready.version, ready.config_hash, ready.detail = "", "", "fault trigger"
            self.out.publish("PROCESS_STATUS", ready.encode())
            self.last_ready = time.monotonic()
        if self.lc.handle_timeout(max(1, int(timeout_s * 1000))) > 0:
            while self.lc.handle_timeout(0) > 0:
                pass

    def close(self) -> None:
        # Drop the LCM instance itself: an open subscriber keeps receiving every datagram
        # of the bus (its read thread wakes for each), and the subscription's handler (a
        # bound method) makes a cycle that only the garbage collector would break.
        self.lc.unsubscribe(self.subscription)
        self.subscription = None
        self.lc = self.out = None  # the publisher holds the instance too
