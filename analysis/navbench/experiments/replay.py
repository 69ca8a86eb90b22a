"""Replaying and watching runs with LCM's own tools: the real ``lcm-logplayer`` (optionally
re-recorded by ``navbench-record``) and ``lcm-spy`` with the project's Java types."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional

from navbench import paths
from navbench.experiments import processes, session


class ToolMissing(RuntimeError):
    """A tool the command needs is not installed; the message says which and how to get it."""


@dataclass
class ReplayResult:
    log: Path
    record: Optional[Path] = None
    # events per channel in the played log and (with record) in the re-recording; LCM's
    # self test is left out of both
    played: Dict[str, int] = field(default_factory=dict)
    recorded: Dict[str, int] = field(default_factory=dict)
    # messages the recorder knows it missed (sequence gaps of the player), and datagrams
    # the kernel dropped at its socket
    lost: int = 0
    kernel_drops: int = 0

    @property
    def missing(self) -> Dict[str, int]:
        """Channel -> events the re-recording lacks (empty when it is complete)."""
        return {
            c: n - self.recorded.get(c, 0)
            for c, n in self.played.items()
            if self.recorded.get(c, 0) < n
        }


def channel_counts(log: Path, channels: Optional[str] = None) -> Dict[str, int]:
    from navbench.analysis import logs

    pattern = re.compile(channels) if channels else None
    counts: Dict[str, int] = {}
    for channel, _utime, _data in logs.iter_events(log):
        if channel in logs.IGNORED_CHANNELS:
            continue
        if pattern is not None and not pattern.search(channel):
            continue
        counts[channel] = counts.get(channel, 0) + 1
    return counts


def log_of(path: Path) -> Path:
    """The log a replay plays: `path` itself, or the run.lcmlog of a run directory (as
    `tables` takes them)."""
    path = Path(path)
    if path.is_dir():
        if not (path / session.LOG_NAME).is_file():
            raise FileNotFoundError(f"{path}: a directory without {session.LOG_NAME}")
        return path / session.LOG_NAME
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such log or run directory")
    return path


def replay(
    log: Path,
    speed: float = 1.0,
    record: Optional[Path] = None,
    channels: Optional[str] = None,
    timeout_s: float = 3600.0,
) -> ReplayResult:
    """Plays `log` on the current bus with lcm-logplayer; with `record`, navbench-record
    records the replay into that file, joined to the bus before the first message is
    played, and the re-recording is compared with the log channel by channel.

    lcm-logplayer paces the log by its receive stamps, which are wall-clock times of the
    recording: speed 1 replays a lockstep run as fast as it was recorded, not in sim time.
    """
    log = Path(log)
    if not log.is_file():
        raise FileNotFoundError(f"log {log} does not exist")
    if not speed > 0:
        raise ValueError(f"--speed must be > 0, got {speed}")
    if record is not None and Path(record).resolve() == log.resolve():
        raise ValueError(f"--record {record} would overwrite the log being replayed")
    player = [str(paths.lcm_bin_dir() / "lcm-logplayer"), f"--speed={speed}"]
    if channels:
        player.append(f"--regexp={channels}")
    player.append(str(log))
    result = ReplayResult(log, Path(record) if record else None)
    # The tools' stderr goes to a scratch directory, never into a run directory.
    with (
        tempfile.TemporaryDirectory(prefix="navbench-replay-") as scratch,
        processes.ProcessGroup(Path(scratch)) as group,
    ):
        if record:
            record = Path(record)
            record.parent.mkdir(parents=True, exist_ok=True)
            record.unlink(missing_ok=True)
            summary_path = Path(scratch) / session.RECORDING_NAME
            session.wait_for_recorder(
                record,
                group.start(
                    session.RECORDER, session.recorder_argv(record, summary_path, lockstep=False)
                ),
            )
        group.start("logplayer", player)
        code = group.wait("logplayer", timeout_s, watch=[session.RECORDER] if record else [])
        if code != 0:
            raise processes.ProcessFailure(group.describe_failure(group.procs["logplayer"], code))
        # lcm-logplayer has sent everything when it exits, so it is all in the recorder's
        # socket: stopped now, the recorder takes it in before it closes the file.
        session.stop_recorder_last(group)
        if record:
            summary = session.read_recording(summary_path) or {}
            result.lost = int(summary.get("lost", 0))
            result.kernel_drops = int(summary.get("kernel_drops", 0))
    if record:
        result.played = channel_counts(log, channels)
        result.recorded = channel_counts(record, channels)
    return result


def java_types_jar() -> Path:
    """Builds the nbmsg Java types with lcm-gen --java into BUILD/java/nbmsg.jar.

    Cached: rebuilt only when a .lcm file is newer than the jar. The jar is written under
    a temporary name and renamed, so a concurrent caller never sees half of one.
    """
    for tool in ("javac", "jar", "java"):
        if shutil.which(tool) is None:
            raise ToolMissing(
                f"lcm-spy needs a JDK ('{tool}' not found): " "apt-get install default-jdk-headless"
            )
    lcm_jar = _lcm_jar()
    sources = paths.lcm_sources()
    if not sources:
        raise ToolMissing(f"no .lcm files in the package or under {paths.repo_root() / 'lcmtypes'}")
    out = paths.build_dir() / "java"
    jar = out / "nbmsg.jar"
    if jar.exists() and all(jar.stat().st_mtime >= s.stat().st_mtime for s in sources):
        return jar
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="java-", dir=out) as work:
        gen = Path(work) / "src"
        classes = Path(work) / "classes"
        gen.mkdir()
        classes.mkdir()
        _check(
            [
                str(paths.lcm_bin_dir() / "lcm-gen"),
                "--java",
                "--jpath",
                str(gen),
                *map(str, sources),
            ],
            "lcm-gen --java",
        )
        java_files = [str(p) for p in gen.rglob("*.java")]
        _check(["javac", "-nowarn", "-cp", str(lcm_jar), "-d", str(classes), *java_files], "javac")
        partial = Path(work) / "nbmsg.jar"
        _check(["jar", "cf", str(partial), "-C", str(classes), "."], "jar")
        os.replace(partial, jar)
    return jar


def _lcm_jar() -> Path:
    jar = (paths.lcm_bin_dir().parent / "share" / "java" / "lcm.jar").resolve()
    if not jar.exists():
        raise ToolMissing(f"lcm.jar not found at {jar}; reinstall the lcm wheel (./navbench setup)")
    return jar


def _check(argv: List[str], what: str) -> None:
    done = subprocess.run(argv, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise RuntimeError(f"{what} failed: {(done.stderr or done.stdout).strip()[:2000]}")


def spy_argv() -> List[str]:
    """lcm-spy (the wheel's real script, which adds lcm.jar itself) with our types on its
    CLASSPATH, so it decodes every nbmsg message by fingerprint."""
    jar = java_types_jar()
    return ["env", f"CLASSPATH={jar}", str(paths.lcm_bin_dir() / "lcm-spy")]


def spy(replay_log: Optional[Path] = None, speed: float = 1.0) -> int:
    """Starts lcm-spy on the current bus; with `replay_log`, also plays that log on the same
    bus (a private namespace has nothing else to watch), then waits for the window to close."""
    argv = spy_argv()
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise ToolMissing(
            "lcm-spy is a Swing window and there is no display (DISPLAY is "
            f"not set); the types are ready in {argv[1].split('=', 1)[1]}"
        )
    print(f"navbench spy: {' '.join(argv)}", file=sys.stderr)
    if replay_log is None:
        return subprocess.call(argv)
    with (
        tempfile.TemporaryDirectory(prefix="navbench-spy-") as scratch,
        processes.ProcessGroup(Path(scratch)) as group,
    ):
        group.start("lcm-spy", argv)
        time.sleep(3.0)  # the JVM must be subscribed before the first message is played
        replay(Path(replay_log), speed=speed)
        print("navbench spy: replay done; close the lcm-spy window to exit", file=sys.stderr)
        return group.procs["lcm-spy"].popen.wait()
