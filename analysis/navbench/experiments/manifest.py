"""manifest.json, the record of a run (docs/experiments.md lists its keys).

Written twice: ``initial`` (what the run is, and its provenance) with status "running"
before the first process starts, so a runner that is itself killed leaves that; then
``conclude`` adds how it went and writes it again, atomically (temp file + rename), so a
reader never sees half a manifest.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import os
import platform
import resource
import shutil
import struct
import subprocess
import sys
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Dict, List, Optional, Sequence

from navbench import paths
from navbench.experiments import session
from navbench.experiments.spec import MANIFEST, finished  # noqa: F401 (the run's record)

if TYPE_CHECKING:  # the runner's own types, for the signatures only
    from navbench.experiments.blame import RunFailure
    from navbench.experiments.prepare import Prepared
    from navbench.experiments.processes import ProcessGroup

# Less than this free after a failure: the disk filled up during the run.
DISK_FULL_BYTES = 64 * 1024


def write(out: Path, manifest: Dict) -> None:
    tmp = out / (MANIFEST + ".tmp")
    tmp.write_text(json.dumps(manifest, indent=2, sort_keys=True) + "\n")
    os.replace(tmp, out / MANIFEST)  # a reader never sees half a manifest


def now() -> str:
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


def sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 16), b""):
            digest.update(block)
    return digest.hexdigest()


def git_revision() -> str:
    try:
        rev = subprocess.run(
            ["git", "-C", str(paths.repo_root()), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(paths.repo_root()), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        return rev + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def tool_versions() -> Dict[str, str]:
    """Python packages the run and its analysis depend on; the nodes' own versions come
    from their PROCESS_STATUS messages (inspect_log)."""
    from importlib import metadata

    versions = {"python": platform.python_version()}
    for package in ("lcm", "numpy", "pandas", "dask", "distributed", "PyYAML"):
        try:
            versions[package] = metadata.version(package)
        except metadata.PackageNotFoundError:
            pass
    return versions


def strategy_defaults(strategy: str) -> Optional[str]:
    done = subprocess.run(
        [str(paths.binary("navbench-planner")), "--strategy", strategy, "--print-defaults"],
        capture_output=True,
        text=True,
        check=False,
    )
    return done.stdout if done.returncode == 0 else None


def initial(prepared: "Prepared") -> Dict:
    """What the run is and where it comes from, with status "running"."""
    from navbench.experiments import ssl_run

    spec, header, options = prepared.spec, prepared.header, prepared.sim_options
    return {
        **ssl_run.manifest_entries(spec),
        "status": "running",
        "reason": "",
        "scenario": str(header.get("name", Path(spec.scenario).stem)),
        "scenario_file": str(spec.scenario),
        "scenario_sha256": sha256(Path(spec.scenario)),
        "strategy": spec.strategy,
        "strategy_params_file": str(spec.params) if spec.params else None,
        "strategy_params": Path(spec.params).read_text() if spec.params else None,
        "strategy_defaults": strategy_defaults(spec.strategy),
        "seed": spec.seed,
        "scenario_seed": header.get("seed"),
        "realism": spec.realism or options.get("realism") or header.get("realism"),
        "division": options.get("division", "B"),
        # the lower-bound metric's limits (lower_bound.DEFAULT_LIMITS keys)
        "limits": {
            "vmax": float(options.get("vmax", 3.0)),
            "amax": float(options.get("accel", 3.0)),
            "brake": float(options.get("brake", 3.0)),
        },
        "deadline_ms": spec.deadline_ms,
        "timeout_s": spec.timeout_s,
        "fault": spec.fault,
        "sim_set": list(spec.sim_set),
        "planner_set": list(spec.planner_set),
        "git_revision": git_revision(),
        "tools": tool_versions(),
        "host": platform.node(),
        "started": now(),
        "log": session.LOG_NAME,
        "argv": prepared.argv,
    }


def inspect_log(log_path: Path, pids: Sequence[int]) -> Dict:
    """One pass over the log: events per channel, SIM_TRUTH frame numbers, and the version
    and config hash each of our processes (by pid) announced in PROCESS_STATUS."""
    from navbench.analysis import logs, messages

    channels: Dict[str, int] = {}
    frames = set()
    nodes: Dict[str, Dict] = {}
    problems: List[str] = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            for channel, _utime, data in logs.iter_events(log_path):
                channels[channel] = channels.get(channel, 0) + 1
                if channel == "SIM_TRUTH" and len(data) >= 24:
                    frames.add(struct.unpack_from(">q", data, 16)[0])
                elif channel == "PROCESS_STATUS":
                    status = messages.decode(data)
                    # Anything decodable may arrive on the channel (a fuzzer's wrong type):
                    # only a process_status_t from one of this run's pids counts.
                    if (
                        status is not None
                        and type(status).__name__ == "process_status_t"
                        and status.pid in pids
                    ):
                        nodes.setdefault(status.participant, {}).update(
                            version=status.version, config_hash=status.config_hash, pid=status.pid
                        )
        except logs.LogError as error:
            problems.append(str(error))
    problems.extend(str(w.message) for w in caught)
    return {"channels": channels, "frames": frames, "nodes": nodes, "problems": problems}


@dataclass
class Outcome:
    """How the run's processes ended: what the manifest's second writing records."""

    group: "ProcessGroup"
    failure: Optional["RunFailure"] = None
    interrupted: str = ""  # "interrupted by SIG..." when a signal ended the run
    codes: Dict[str, Optional[int]] = field(default_factory=dict)  # exit codes
    leftovers: List[int] = field(default_factory=list)
    fault_applied_at: Optional[int] = None
    # time.monotonic() and the runner's children's rusage when the first process started
    started: float = 0.0
    cpu_before: Optional[resource.struct_rusage] = None
    # time.monotonic() when the last process had stopped (0: not yet)
    stopped: float = 0.0

    def wall_and_cpu_s(self):
        """Wall time since the start, and the CPU of every process of the run (the
        runner's reaped children): against the wall time, whether the run was CPU-bound."""
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        before = self.cpu_before or after
        cpu_s = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        # the run ends with its last process, not with the inspection of its log
        return (self.stopped or time.monotonic()) - self.started, cpu_s


def _rounded(seconds: Optional[float]) -> Optional[float]:
    return None if seconds is None else round(seconds, 3)


def _disk_full_reason(reason: str, out: Path) -> str:
    try:
        free = shutil.disk_usage(out).free
    except OSError:
        return reason
    if free >= DISK_FULL_BYTES:
        return reason
    # the failed process's own stderr may be empty: it is on the same full disk
    first, _, rest = reason.partition("\n")
    return (
        f"{first}: the disk under {out} is full ({free // 1024} kB free, No space left "
        f"on device)" + (f"\n{rest}" if rest else "")
    )


def _read_json(path: Path) -> Dict:
    if not path.exists():
        return {}
    try:
        return json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return {}


def _recorded(prepared: "Prepared", outcome: Outcome, summary: Dict):
    """(what the log holds, SIM_TRUTH frames it lacks, the recorder's accounting)."""
    procs = outcome.group.procs
    log_path = prepared.log_path
    pids = [proc.popen.pid for proc in procs.values()]
    seen = (
        inspect_log(log_path, pids)
        if log_path.exists()
        else {"channels": {}, "frames": set(), "nodes": {}, "problems": [f"{log_path}: no log"]}
    )
    published = int(summary.get("frames") or (max(seen["frames"]) + 1 if seen["frames"] else 0))
    missing = [k for k in range(published) if k not in seen["frames"]]
    recording = session.account(
        session.read_recording(prepared.recording_path) or {},
        {proc.popen.pid: name for name, proc in procs.items()},
        ended_cleanly=[
            name
            for name, code in outcome.codes.items()
            # an ssl run's recorder is no lockstep participant, and only those announce
            # themselves (PROCESS_STATUS) in the recording
            if code == 0 and not (name == session.RECORDER and prepared.spec.simulator == "ssl")
        ],
    )
    return seen, missing, recording


def _reason(prepared: "Prepared", outcome: Outcome, missing: List[int], recording) -> str:
    """Why the run failed, or "" when it did not."""
    failure = outcome.failure
    reason = outcome.interrupted or (str(failure) if failure else "")
    if failure is not None:
        reason = _disk_full_reason(reason, prepared.out)
    if outcome.leftovers and not reason:
        reason = f"processes left after the run: {outcome.leftovers}"
    if not reason and (recording.problems or missing):
        # The record is the run's result: a run whose own messages are not all in it
        # has no result, however cleanly its processes ended.
        reason = "the recording lacks messages of the run's own processes: " + "; ".join(
            recording.problems or [f"{len(missing)} SIM_TRUTH frame(s), first {missing[:5]}"]
        )
    return reason


def how_it_went(prepared: "Prepared", outcome: Outcome) -> Dict:
    """The manifest keys of the run's end (status, reason, blame, times, accounting)."""
    summary = _read_json(prepared.summary_path)
    seen, missing, recording = _recorded(prepared, outcome, summary)
    reason = _reason(prepared, outcome, missing, recording)
    failure, log_path = outcome.failure, prepared.log_path
    wall, cpu_s = outcome.wall_and_cpu_s()
    sim_time = summary.get("sim_time_s")
    return {
        "status": "failed" if reason else "ok",
        "reason": reason,
        "interrupted": bool(outcome.interrupted),
        # who is to blame, what happened to it, and who noticed (blame.RunFailure)
        "failed_process": failure.process if failure else None,
        "failure_cause": failure.cause if failure else None,
        "detected_by": failure.detected_by if failure else None,
        "stderr_tail": failure.tail if failure else None,
        "ended": now(),
        "wall_time_s": round(wall, 3),
        "sim_time_s": sim_time,
        "real_time_factor": round(sim_time / wall, 2) if sim_time and wall > 0 else None,
        "cpu_s": round(cpu_s, 3),
        "log_bytes": log_path.stat().st_size if log_path.exists() else 0,
        "frames": summary.get("frames"),
        "exit_codes": outcome.codes,
        "processes": {
            name: {
                "pid": proc.popen.pid,
                "exit_code": outcome.codes.get(name),
                "stderr": proc.stderr_path.name,
                # the process's own CPU time, user + system (processes.MeteredPopen)
                "cpu_s": _rounded(getattr(proc.popen, "cpu_s", None)),
            }
            for name, proc in outcome.group.procs.items()
        },
        "leftover_pids": outcome.leftovers,
        "fault_applied_at_frame": outcome.fault_applied_at,
        "channels": seen["channels"],
        "node_versions": seen["nodes"],
        "log_problems": seen["problems"],
        "missing_truth_frames": len(missing),
        "recording": recording.as_dict(),
        "rejected_inputs": summary.get("rejected", {}),
    }


def conclude(prepared: "Prepared", manifest: Dict, outcome: Outcome) -> Dict:
    """Adds how the run went to `manifest` and writes it; never leaves "running" behind."""
    out = prepared.out
    try:
        manifest.update(how_it_went(prepared, outcome))
        try:
            write(out, manifest)
        except OSError as error:
            # A full disk: the run has failed already (or fails now); keep the reason rather
            # than lose it to a traceback. The previous manifest says "running", not "done".
            (out / (MANIFEST + ".tmp")).unlink(missing_ok=True)
            reason = manifest["reason"]
            reason = (
                reason + "\n" if reason else ""
            ) + f"{out / MANIFEST} could not be written: {error.strerror}"
            manifest.update({"status": "failed", "reason": reason})
            print(f"navbench run {prepared.spec.key()}: {reason}", file=sys.stderr)
    except Exception as error:
        # A bug of the runner's own bookkeeping must not leave "running" behind.
        manifest.update(
            status="failed",
            ended=now(),
            reason=f"the runner failed while concluding the run: "
            f"{type(error).__name__}: {error}",
        )
        write(out, manifest)
        raise
    return manifest
