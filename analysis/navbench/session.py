"""One lockstep session on the current (isolated) bus: the real lcm-logger, the
simulator and its participants, supervised together and always stopped together."""

from __future__ import annotations

import json
import os
import warnings
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

from navbench import bus, paths

LOG_NAME = "run.lcmlog"
# The logger is no lockstep participant; the simulator watches its file instead
# (--log-witness, docs/lockstep.md), which needs the logger to flush every millisecond.
# A large kernel buffer (capped by net.core.rmem_max) helps it ride out busy moments.
LOGGER_URL = bus.RUN_LCM_URL


def logger_argv(log_path: Path, *extra: str) -> List[str]:
    """The real lcm-logger as every navbench recording starts it: flushing every 1 ms (the
    simulator's log witness watches the file), overwriting `log_path`."""
    return [str(bus.lcm_bin_dir() / "lcm-logger"), "--quiet", "--force", "--lcm-url",
            LOGGER_URL, "--flush-interval=1", *extra, str(log_path)]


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


def wait_for_logger(log_path: Path, timeout_s: float = 20.0) -> None:
    """Returns once the logger is subscribed and writing (a probe of ours is in the file).

    LCM has no discovery, and the simulator's first frames would otherwise be lost.
    """
    if not drain_logger(log_path, timeout_s):
        raise bus.ProcessFailure(f"lcm-logger wrote nothing to {log_path} within "
                                 f"{timeout_s:.0f} s")


def drain_logger(log_path: Path, timeout_s: float = 2.0) -> bool:
    """Waits until the logger has written everything sent on the bus before this call.

    Processes publish their final PROCESS_STATUS just before they exit; a logger stopped
    right then loses what still waits in its queue. This publishes a probe with a unique
    token until the token is in the file: on loopback every earlier message was queued at
    the logger's socket before the probe, and the logger writes in arrival order (a probe
    more than 1 ms after its last flush also makes it flush). The file may not exist yet
    (a logger just started). False if `timeout_s` passes.
    """
    import lcm

    token = f"drain {os.getpid()} {time.monotonic_ns()}".encode()
    try:
        offset = log_path.stat().st_size
    except OSError:
        offset = 0
    lc = lcm.LCM()
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        lc.publish("NAVBENCH_PROBE", token)
        time.sleep(0.01)
        try:
            with open(log_path, "rb") as log:
                log.seek(max(0, offset - len(token)))
                if token in log.read():
                    return True
        except OSError:
            continue
    return False


def run_session(out_dir: Path, sim_args: Sequence[str],
                participants: Sequence[Tuple[str, Sequence[str]]],
                timeout_s: float = 600.0) -> SessionResult:
    """Runs the simulator with `participants` (name, argv) until the simulator ends.

    Must be called inside a private namespace (bus.reexec_isolated). Raises
    bus.ProcessFailure naming the process when one fails; everything is stopped either way.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    log_path = out_dir / LOG_NAME
    summary_path = out_dir / "sim_summary.json"
    for stale in (log_path, summary_path):
        stale.unlink(missing_ok=True)
    names = [name for name, _ in participants]
    start = time.monotonic()
    with bus.ProcessGroup(out_dir) as group:
        group.start("logger", logger_argv(log_path))
        wait_for_logger(log_path)
        for name, argv in participants:
            group.start(name, argv)
        group.start("sim", [str(paths.binary("navbench-sim")), "--participants", ",".join(names),
                            "--summary-json", str(summary_path), "--log-witness", str(log_path),
                            *sim_args])
        code = group.wait("sim", timeout_s, watch=names + ["logger"])
        if code != 0:
            raise bus.ProcessFailure(group.describe_failure(group.procs["sim"], code))
        for name in names:
            group.wait(name, 20.0)
        drain_logger(log_path)  # the participants' final PROCESS_STATUS
        codes = group.stop_all()
        leftovers = group.leftovers()
    summary = json.loads(summary_path.read_text()) if summary_path.exists() else {}
    failed = {n: c for n, c in codes.items() if n != "logger" and c not in (0, None)}
    if failed:
        raise bus.ProcessFailure(f"processes failed: {failed}")
    missing = missing_truth_frames(log_path, int(summary.get("frames", 0)))
    if missing:
        warnings.warn(f"{log_path}: the logger missed {len(missing)} of {summary['frames']} "
                      f"SIM_TRUTH frames (first: {missing[:5]})", stacklevel=2)
    return SessionResult(out_dir, log_path, summary, codes, time.monotonic() - start, leftovers,
                         missing)


def missing_truth_frames(log_path: Path, frames_published: int) -> List[int]:
    """Frame numbers 0..frames_published-1 that have no SIM_TRUTH event in the log."""
    from navbench import logs

    seen = {m.frame_number for m in logs.read_log(log_path, ["SIM_TRUTH"]).channel("SIM_TRUTH")}
    return [k for k in range(frames_published) if k not in seen]
