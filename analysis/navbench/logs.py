"""Reading LCM logs: events -> decoded messages -> tidy DataFrames keyed by sim time.

Logs come from the real ``lcm-logger`` (live or while ``lcm-logplayer`` replays). Every
message carries its own sim time (``utime``), so receive time is never used for science:
a replayed log has replay-time receive stamps.
"""

from __future__ import annotations

import warnings
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, Iterable, Iterator, List, Optional, Tuple

import pandas as pd

from navbench import msgs

# Channels written by LCM itself or by our tooling, not part of a run's science.
IGNORED_CHANNELS = frozenset({"LCM_SELF_TEST", "NAVBENCH_PROBE"})


class LogError(RuntimeError):
    """A log that cannot be read at all (missing, empty, not an LCM log)."""


@dataclass
class Log:
    path: Path
    # channel -> messages in log order
    messages: Dict[str, List[object]] = field(default_factory=dict)
    # why events were skipped -> count
    skipped: Counter = field(default_factory=Counter)
    # human-readable problems (e.g. a truncated tail)
    problems: List[str] = field(default_factory=list)
    events: int = 0
    bytes_read: int = 0

    def channel(self, name: str) -> List[object]:
        return self.messages.get(name, [])


def iter_events(path: Path) -> Iterator[Tuple[str, int, bytes]]:
    """Yields (channel, receive utime, payload) for each event; warns on a bad tail."""
    import lcm

    path = Path(path)
    if not path.exists():
        raise LogError(f"{path}: no such log")
    if path.stat().st_size == 0:
        raise LogError(f"{path}: the log is empty")
    try:
        log = lcm.EventLog(str(path), "r")
    except (IOError, OSError, ValueError) as error:
        raise LogError(f"{path}: not an LCM log ({error})") from error
    size = path.stat().st_size
    count = 0
    position = 0
    try:
        while True:
            try:
                event = log.read_next_event()
            except (IOError, OSError, ValueError) as error:
                warnings.warn(f"{path}: stopped at a corrupt event after {count} events "
                              f"({error}); using what came before", stacklevel=2)
                return
            if event is None:
                break
            count += 1
            # sync word, event number, timestamp, channel length, data length, then both
            position += 28 + len(event.channel.encode()) + len(event.data)
            yield event.channel, event.timestamp, event.data
        if position < size:
            warnings.warn(f"{path}: {size - position} trailing bytes after event {count} "
                          "are not a complete event (truncated log?); using what came before",
                          stacklevel=2)
    finally:
        log.close()


def read_log(path: Path, channels: Optional[Iterable[str]] = None) -> Log:
    """Decodes every event of `path` (or only `channels`) into a Log."""
    wanted = set(channels) if channels is not None else None
    result = Log(Path(path))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        for channel, _recv_utime, data in iter_events(path):
            result.events += 1
            result.bytes_read += len(data)
            if channel in IGNORED_CHANNELS:
                result.skipped[f"ignored:{channel}"] += 1
                continue
            if wanted is not None and channel not in wanted:
                continue
            message = msgs.decode(data)
            if message is None:
                result.skipped[f"undecodable:{channel}"] += 1
                continue
            result.messages.setdefault(channel, []).append(message)
    result.problems.extend(str(w.message) for w in caught)
    for problem in result.problems:
        warnings.warn(problem, stacklevel=2)
    return result


def truth_robots(log: Log) -> pd.DataFrame:
    """One row per robot per SIM_TRUTH frame: t_s, frame, team, id, x, y, theta, vx, vy..."""
    rows = []
    for msg in log.channel("SIM_TRUTH"):
        for r in msg.robots:
            rows.append((msg.utime * 1e-6, msg.frame_number, r.team, r.id, r.x, r.y, r.theta,
                         r.vx, r.vy, r.omega, r.tilt))
    return pd.DataFrame(rows, columns=["t_s", "frame", "team", "id", "x", "y", "theta",
                                       "vx", "vy", "omega", "tilt"])


def vision_robots(log: Log) -> pd.DataFrame:
    """One row per robot detection: t_s (sent), capture_t_s (stamped), frame, team, id..."""
    rows = []
    for msg in log.channel("VISION"):
        for r in msg.robots:
            rows.append((msg.utime * 1e-6, msg.capture_utime * 1e-6, msg.frame_number, r.team,
                         r.id, r.x, r.y, r.theta, r.confidence))
    return pd.DataFrame(rows, columns=["t_s", "capture_t_s", "frame", "team", "id", "x", "y",
                                       "theta", "confidence"])


def commands(log: Log) -> pd.DataFrame:
    """One row per robot command: t_s (of the answered vision frame), team, id, vx, vy..."""
    rows = []
    for channel in ("COMMANDS_BLUE", "COMMANDS_YELLOW"):
        for msg in log.channel(channel):
            for c in msg.commands:
                rows.append((msg.utime * 1e-6, msg.vision_frame, msg.team, c.id, c.frame, c.vx,
                             c.vy, c.omega))
    frame = pd.DataFrame(rows, columns=["t_s", "vision_frame", "team", "id", "frame", "vx",
                                        "vy", "omega"])
    return frame.sort_values("t_s", kind="stable").reset_index(drop=True)
