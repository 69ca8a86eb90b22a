"""One lockstep session on the current (isolated) bus: navbench-record, the simulator and
its participants, supervised together and always stopped together.

Every navbench recording is made by ``navbench-record`` (recorder/, docs/recording.md): it
writes the standard LCM log format, takes part in the lockstep (the simulator waits for
it, so it can never fall behind), and accounts for every sender's messages by their
sequence numbers, so a recording says exactly what it lacks and whose it was.
"""

from __future__ import annotations

import json
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, Iterable, List, Optional, Sequence, Tuple

from navbench import paths
from navbench.experiments import processes

LOG_NAME = "run.lcmlog"
RECORDING_NAME = "recording.json"
# The recorder's lockstep participant name (and its process name in a run).
RECORDER = "recorder"


def recorder_argv(
    log_path: Path, summary_path: Optional[Path] = None, lockstep: bool = True
) -> List[str]:
    """navbench-record as every navbench recording starts it, overwriting `log_path`; a
    lockstep participant named RECORDER unless `lockstep` is False (a replay)."""
    argv = [str(paths.binary("navbench-record")), "--out", str(log_path), "--force", "--quiet"]
    if lockstep:
        argv += ["--lockstep", RECORDER]
    if summary_path is not None:
        argv += ["--summary-json", str(summary_path)]
    return argv


def wait_for_recorder(log_path: Path, proc: processes.Supervised, timeout_s: float = 20.0) -> None:
    """Returns once the recorder has joined the bus: it creates its log only after that,
    so nothing published from now on is missed. Raises ProcessFailure otherwise."""
    deadline = time.monotonic() + timeout_s
    while not Path(log_path).exists():
        code = proc.popen.poll()
        if code is not None:
            raise processes.ProcessFailure(processes.ProcessGroup.describe_failure(proc, code))
        if time.monotonic() > deadline:
            raise processes.ProcessFailure(
                f"navbench-record did not create {log_path} within " f"{timeout_s:.0f} s"
            )
        time.sleep(0.005)


def stop_recorder_last(group: processes.ProcessGroup) -> Dict[str, Optional[int]]:
    """Stops everything, the recorder last: it takes in what the others sent before they
    ended (their final PROCESS_STATUS) and only then closes the log."""
    others = [name for name in group.procs if name != RECORDER]
    codes = {name: group.stop(name) for name in others}
    if RECORDER in group.procs:
        codes[RECORDER] = group.stop(RECORDER, grace_s=10.0)
    return codes


@dataclass
class RecordingAccount:
    """What a recording holds and lacks, split into the run's own senders (a process of the
    run that announced its pid in PROCESS_STATUS) and everyone else."""

    messages: int = 0
    kernel_drops: int = 0
    malformed_datagrams: int = 0
    own: Dict[str, Dict] = field(default_factory=dict)  # participant -> counts
    foreign: Dict[str, int] = field(
        default_factory=lambda: {"senders": 0, "messages": 0, "lost": 0}
    )
    problems: List[str] = field(default_factory=list)  # own losses, in words

    @property
    def own_lost(self) -> int:
        return sum(entry["lost"] for entry in self.own.values())

    def as_dict(self) -> Dict:
        return {
            "messages": self.messages,
            "kernel_drops": self.kernel_drops,
            "malformed_datagrams": self.malformed_datagrams,
            "own": self.own,
            "own_lost": self.own_lost,
            "foreign": self.foreign,
            "problems": self.problems,
        }


def account(
    summary: Dict, own: Dict[int, str], ended_cleanly: Iterable[str] = ()
) -> RecordingAccount:
    """Splits a recorder summary (its --summary-json) by sender.

    `own` maps the pids of the run's processes to their names; a sender is theirs when it
    announced one of those pids in PROCESS_STATUS (every navbench node does). An own sender
    lost what its sequence numbers skipped, plus everything before its first recorded
    message (every process of a run starts after the recorder joined the bus, and LCM
    numbers a sender's messages from 0). A process in `ended_cleanly` must be in the
    recording with its final PROCESS_STATUS: that is the one loss no later sequence number
    would reveal.
    """
    result = RecordingAccount(
        messages=int(summary.get("messages", 0)),
        kernel_drops=int(summary.get("kernel_drops", 0)),
        malformed_datagrams=int(summary.get("malformed_datagrams", 0)),
    )
    finals = set()
    for sender in summary.get("senders", []):
        name = own.get(int(sender.get("pid") or 0))
        if name is None:
            result.foreign["senders"] += 1
            result.foreign["messages"] += int(sender["messages"])
            result.foreign["lost"] += int(sender["lost"])
            continue
        lost = int(sender["lost"]) + int(sender["first_seqno"])
        entry = result.own.setdefault(name, {"messages": 0, "lost": 0})
        entry["messages"] += int(sender["messages"])
        entry["lost"] += lost
        if lost:
            result.problems.append(
                f"{name}: {lost} message(s) lost (sender " f"{sender['address']})"
            )
        if sender.get("final_status"):
            finals.add(name)
    for name in ended_cleanly:
        if name not in result.own:
            result.problems.append(f"{name}: nothing of it is in the recording")
        elif name not in finals:
            result.problems.append(f"{name}: its final PROCESS_STATUS is not in the recording")
    return result


def read_recording(path: Path) -> Optional[Dict]:
    """The recorder's summary, or None when it wrote none (it was killed)."""
    try:
        return json.loads(Path(path).read_text())
    except (OSError, json.JSONDecodeError):
        return None


@dataclass
class SessionResult:
    out_dir: Path
    log_path: Path
    sim_summary: Dict
    exit_codes: Dict[str, Optional[int]]
    wall_time_s: float
    leftovers: List[int] = field(default_factory=list)
    # SIM_TRUTH frames the simulator published but the log lacks (should be empty)
    missing_frames: List[int] = field(default_factory=list)
    recording: Optional[RecordingAccount] = None


def run_session(
    out_dir: Path,
    sim_args: Sequence[str],
    participants: Sequence[Tuple[str, Sequence[str]]],
    timeout_s: float = 600.0,
) -> SessionResult:
    """Runs the simulator with `participants` (name, argv) until the simulator ends.

    Must be called inside a private namespace (bus.reexec_isolated). Raises
    processes.ProcessFailure naming the process when one fails, or when the recording lost a
    message of the session's processes; everything is stopped either way.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    log_path = out_dir / LOG_NAME
    summary_path = out_dir / "sim_summary.json"
    recording_path = out_dir / RECORDING_NAME
    for stale in (log_path, summary_path, recording_path):
        stale.unlink(missing_ok=True)
    names = [name for name, _ in participants]
    start = time.monotonic()
    with processes.ProcessGroup(out_dir) as group:
        wait_for_recorder(log_path, group.start(RECORDER, recorder_argv(log_path, recording_path)))
        for name, argv in participants:
            group.start(name, argv)
        group.start(
            "sim",
            [
                str(paths.binary("navbench-sim")),
                "--participants",
                ",".join([*names, RECORDER]),
                "--summary-json",
                str(summary_path),
                *sim_args,
            ],
        )
        code = group.wait("sim", timeout_s, watch=[*names, RECORDER])
        if code != 0:
            raise processes.ProcessFailure(group.describe_failure(group.procs["sim"], code))
        for name in names:
            group.wait(name, 20.0)
        codes = stop_recorder_last(group)
        leftovers = group.leftovers()
        pids = {proc.popen.pid: name for name, proc in group.procs.items()}
    summary = json.loads(summary_path.read_text()) if summary_path.exists() else {}
    recording, missing = _check_session(codes, pids, recording_path, log_path, summary)
    return SessionResult(
        out_dir, log_path, summary, codes, time.monotonic() - start, leftovers, missing, recording
    )


def _check_session(codes, pids, recording_path: Path, log_path: Path, summary: Dict):
    """(the recording's account, the SIM_TRUTH frames missing); raises ProcessFailure when
    a process failed or the recording lacks messages of the session's own processes."""
    failed = {n: c for n, c in codes.items() if c not in (0, None)}
    if failed:
        raise processes.ProcessFailure(f"processes failed: {failed}")
    # The session's participants may be test scripts that never say who they are; the
    # simulator and the recorder always do.
    recording = account(read_recording(recording_path) or {}, pids, ended_cleanly=["sim", RECORDER])
    if recording.problems:
        raise processes.ProcessFailure(
            "the recording lacks messages of the session's own "
            "processes: " + "; ".join(recording.problems)
        )
    missing = missing_truth_frames(log_path, int(summary.get("frames", 0)))
    if missing:
        warnings.warn(
            f"{log_path}: {len(missing)} of {summary['frames']} SIM_TRUTH frames "
            f"are missing (first: {missing[:5]})",
            stacklevel=3,
        )
    return recording, missing


def missing_truth_frames(log_path: Path, frames_published: int) -> List[int]:
    """Frame numbers 0..frames_published-1 that have no SIM_TRUTH event in the log."""
    from navbench.analysis import logs

    seen = {m.frame_number for m in logs.read_log(log_path, ["SIM_TRUTH"]).channel("SIM_TRUTH")}
    return [k for k in range(frames_published) if k not in seen]
