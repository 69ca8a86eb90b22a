"""Replaying and watching runs with LCM's own tools: the real ``lcm-logplayer`` (optionally
re-recorded by the real ``lcm-logger``) and ``lcm-spy`` with the project's Java types."""

from __future__ import annotations

import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import List, Optional

from navbench import bus, paths, session


class ToolMissing(RuntimeError):
    """A tool the command needs is not installed; the message says which and how to get it."""


def replay(log: Path, speed: float = 1.0, record: Optional[Path] = None,
           channels: Optional[str] = None, timeout_s: float = 3600.0) -> Optional[Path]:
    """Plays `log` on the current bus with lcm-logplayer; with `record`, lcm-logger records
    the replay into that file, started and probed before the first message is played."""
    log = Path(log)
    if not log.is_file():
        raise FileNotFoundError(f"log {log} does not exist")
    if not speed > 0:
        raise ValueError(f"--speed must be > 0, got {speed}")
    player = [str(bus.lcm_bin_dir() / "lcm-logplayer"), f"--speed={speed}"]
    if channels:
        player.append(f"--regexp={channels}")
    player.append(str(log))
    out_dir = Path(record).parent if record else Path(log).parent
    with bus.ProcessGroup(out_dir) as group:
        if record:
            record = Path(record)
            record.unlink(missing_ok=True)
            group.start("replay-logger", [str(bus.lcm_bin_dir() / "lcm-logger"), "--quiet",
                                          "--force", "--lcm-url", session.LOGGER_URL,
                                          "--flush-interval=1", str(record)])
            session.wait_for_logger(record)
        group.start("logplayer", player)
        code = group.wait("logplayer", timeout_s, watch=["replay-logger"] if record else [])
        if code != 0:
            raise bus.ProcessFailure(group.describe_failure(group.procs["logplayer"], code))
        if record:
            # lcm-logplayer exits as soon as it has sent the last message; give the logger
            # a moment to write it before it is stopped.
            _settle(record)
        group.stop_all()
    return record


def _settle(path: Path, quiet_s: float = 0.5, limit_s: float = 10.0) -> None:
    """Waits until `path` has stopped growing for quiet_s."""
    end = time.monotonic() + limit_s
    size = -1
    while time.monotonic() < end:
        now = path.stat().st_size if path.exists() else 0
        if now == size:
            return
        size = now
        time.sleep(quiet_s)


def java_types_jar() -> Path:
    """Builds the nbmsg Java types with lcm-gen --java into build/java/nbmsg.jar (cached)."""
    for tool in ("javac", "jar", "java"):
        if shutil.which(tool) is None:
            raise ToolMissing(f"lcm-spy needs a JDK ('{tool}' not found): "
                              "apt-get install default-jdk-headless")
    lcm_jar = _lcm_jar()
    sources = sorted((paths.repo_root() / "lcmtypes").glob("*.lcm"))
    out = paths.build_dir() / "java"
    jar = out / "nbmsg.jar"
    if jar.exists() and all(jar.stat().st_mtime >= s.stat().st_mtime for s in sources):
        return jar
    gen = out / "src"
    classes = out / "classes"
    for d in (gen, classes):
        shutil.rmtree(d, ignore_errors=True)
        d.mkdir(parents=True)
    _check([str(bus.lcm_bin_dir() / "lcm-gen"), "--java", "--jpath", str(gen),
            *map(str, sources)], "lcm-gen --java")
    java_files = [str(p) for p in gen.rglob("*.java")]
    _check(["javac", "-nowarn", "-cp", str(lcm_jar), "-d", str(classes), *java_files], "javac")
    _check(["jar", "cf", str(jar), "-C", str(classes), "."], "jar")
    return jar


def _lcm_jar() -> Path:
    jar = (bus.lcm_bin_dir().parent / "share" / "java" / "lcm.jar").resolve()
    if not jar.exists():
        raise ToolMissing(f"lcm.jar not found at {jar}; reinstall the lcm wheel (./navbench setup)")
    return jar


def _check(argv: List[str], what: str) -> None:
    done = subprocess.run(argv, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise RuntimeError(f"{what} failed: {(done.stderr or done.stdout).strip()[:2000]}")


def spy_argv() -> List[str]:
    jar = java_types_jar()
    return ["env", f"CLASSPATH={jar}", str(bus.lcm_bin_dir() / "lcm-spy")]


def spy() -> int:
    argv = spy_argv()
    print(f"navbench spy: {' '.join(argv)}", file=sys.stderr)
    return subprocess.call(argv)
