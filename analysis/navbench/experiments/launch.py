"""Starting and stopping a run's processes, in the order the lockstep needs.

navbench-record first, probed until it has joined the bus (LCM has no discovery: what is
published before a subscriber exists is lost), then the participants, then the simulator,
which waits for all of them to announce READY. At the end everything is stopped, the
recorder last, whatever happened.
"""

from __future__ import annotations

from typing import Dict, List, Optional, Tuple

from navbench.experiments import processes, session
from navbench.experiments.faults import FaultTrigger
from navbench.experiments.prepare import Prepared
from navbench.experiments.spec import PARTICIPANTS
from navbench.experiments.supervise import StopRequests, continue_stopped


def start_recorder_and_participants(
    prepared: Prepared, group: processes.ProcessGroup, stop: StopRequests
) -> None:
    """The recorder (returns once it is on the bus), then every participant; raises
    processes.ProcessFailure when the recorder never joins, Interrupted on a signal."""
    recorder = group.start(session.RECORDER, prepared.argv[session.RECORDER])
    session.wait_for_recorder(prepared.log_path, recorder)
    stop.check()
    for name in PARTICIPANTS:
        group.start(name, prepared.argv[name])
    stop.check()


def start_sim(prepared: Prepared, group: processes.ProcessGroup) -> None:
    group.start("sim", prepared.argv["sim"])


def shutdown(
    group: processes.ProcessGroup, trigger: Optional[FaultTrigger]
) -> Tuple[Dict[str, Optional[int]], List[int]]:
    """Stops everything (SIGINT, grace, SIGKILL to every group), the recorder last so that
    it takes in the others' final PROCESS_STATUS before it closes the log; a stopped
    process is continued first. Returns the exit codes and the pids left alive."""
    if trigger is not None:
        trigger.close()
    continue_stopped(group)
    codes = session.stop_recorder_last(group)
    return codes, group.leftovers()
