"""Who is to blame when a run fails, in words: the process, what happened to it (a fixed
phrase a script can group by), who noticed, and the tails of the stderr logs that say so
(docs/experiments.md, "Failures")."""

from __future__ import annotations

import re
import signal

from navbench.experiments import processes, session


class RunFailure(processes.ProcessFailure):
    """A run-ending failure: the process to blame, what happened to it (`cause`), who
    noticed (`detected_by`: the process itself when it died, "sim" when the simulator's
    deadlines caught it, "runner" for the runner's own watchdogs) and the stderr tail."""

    def __init__(
        self,
        message: str,
        process: str = "",
        tail: str = "",
        cause: str = "",
        detected_by: str = "",
    ):
        super().__init__(message)
        self.process = process
        self.tail = tail
        self.cause = cause
        self.detected_by = detected_by


_FAILURE_WORDS = re.compile(r"error|fail|missed|deadline|abort|fatal|cannot|invalid", re.I)


# Exit statuses with a meaning for the blame (simulator/node/sim_node.cpp, common/node
# lockstep.hpp): the simulator names the process it caught, a participant's 2 says that the
# simulator failed or went silent, i.e. it is a consequence and not the cause.
SIM_DEADLINE_MISSED = 3
SIM_NOT_READY = 4
PARTICIPANT_SIM_GONE = 2


def how(code: int) -> str:
    if code < 0:
        try:
            return f"was killed by signal {signal.Signals(-code).name}"
        except ValueError:
            return f"was killed by signal {-code}"
    return f"exited with status {code}"


def telling_line(tail: str) -> str:
    """The line that says why: the last one that reports a failure (a node prints its
    summary after it), else the last line."""
    lines = [line.strip() for line in tail.splitlines() if line.strip()]
    verdicts = [line for line in lines if "run failed:" in line]  # navbench-sim's own
    telling = verdicts or [line for line in lines if _FAILURE_WORDS.search(line)]
    return (telling or lines or [""])[-1]


def tails(*procs: processes.Supervised) -> str:
    out = ""
    for proc in procs:
        tail = proc.tail()
        if tail:
            out += f"\nlast lines of {proc.stderr_path.name}:\n{tail}"
    return out


def describe(proc: processes.Supervised, code: int) -> RunFailure:
    """`proc` ended by itself (or by a signal): it is the one to blame."""
    tail = proc.tail()
    last = telling_line(tail)
    message = f"{proc.name} {how(code)}" + (f": {last}" if last else " (its stderr is empty)")
    return RunFailure(
        message + tails(proc), proc.name, tail, how(code).replace("was ", ""), proc.name
    )


def stopped_note(proc: processes.Supervised) -> str:
    # A hung process is usually blocked or spinning; one in state T was stopped by a
    # signal (SIGSTOP, Ctrl-Z): worth saying, it is the first thing to look for.
    stopped = processes.process_state(proc.popen.pid) in ("T", "t")
    return " (it is stopped: process state T)" if stopped else ""


def blame_sim(group: processes.ProcessGroup, code: int) -> RunFailure:
    """The simulator failed. When it failed because it caught another process (a late
    participant, the recorder among them), that process is to blame; the
    simulator's own line follows as the evidence."""
    sim = group.procs["sim"]
    tail = sim.tail()
    said = f"sim {how(code)}: {telling_line(tail)}"
    # (culprit, cause: a fixed phrase a script can group by, detail for the message)
    culprit, cause, detail, alias = "", "", "", ""
    if code == SIM_DEADLINE_MISSED:
        found = re.search(
            r"participant\(s\) (.+?) missed the (\d+) ms deadline for frame (\d+)", tail
        )
        if found:
            culprit, cause = found.group(1).split(", ")[0], "missed its lockstep deadline"
            detail = f" ({found.group(2)} ms, frame {found.group(3)}): hung or too slow"
    elif code == SIM_NOT_READY:
        found = re.search(r"participants not ready after \d+ ms: (.+)", tail)
        if found:
            culprit, cause = found.group(1).split(", ")[0].strip(), "never announced READY"
    proc = group.procs.get(culprit)
    if proc is None:  # the simulator's own failure (or one it did not explain)
        return describe(sim, code)
    own = proc.popen.poll()
    if own not in (None, 0, PARTICIPANT_SIM_GONE):
        # It died, which is more precise than the simulator's "late".
        cause, first = how(own).replace("was ", ""), f"{proc.name}{alias} {how(own)}"
    else:
        first = f"{proc.name}{alias} {cause}{detail}{stopped_note(proc)}"
    evidence = tails(sim, proc)
    return RunFailure(f"{first}; {said}" + evidence, proc.name, evidence.strip(), cause, "sim")


def sim_hung(group: processes.ProcessGroup, evidence: str) -> RunFailure:
    sim = group.procs["sim"]
    others = [p for n, p in group.procs.items() if n != "sim"]
    return RunFailure(
        f"sim hung: no progress{stopped_note(sim)}: {evidence}" + tails(sim, *others),
        "sim",
        sim.tail(),
        "hung: no progress",
        "runner",
    )


def recorder_never_joined(
    group: processes.ProcessGroup, error: processes.ProcessFailure
) -> RunFailure:
    """session.wait_for_recorder gave up: the recorder is to blame."""
    recorder = group.procs.get(session.RECORDER)
    return RunFailure(
        str(error),
        session.RECORDER,
        recorder.tail() if recorder else "",
        "never joined the bus",
        "runner",
    )
