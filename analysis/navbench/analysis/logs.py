"""Reading LCM logs: events -> decoded messages -> tidy DataFrames keyed by sim time.

Logs come from ``navbench-record`` or the real ``lcm-logger`` (live, or while
``lcm-logplayer`` replays): the standard LCM log format. Every
message carries its own sim time (``utime``), so receive time is never used for science:
a replayed log has replay-time receive stamps.
"""

from __future__ import annotations

import struct
import warnings
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, Iterable, Iterator, List, Optional, Tuple

import numpy as np
import pandas as pd

from navbench.analysis import messages, plausible, vision_truth, wire

# Channels written by LCM itself or by our tooling, not part of a run's science.
IGNORED_CHANNELS = frozenset({"LCM_SELF_TEST", "NAVBENCH_PROBE"})


# the first four bytes of every LCM log event (big-endian 0xEDA1DA01)
LCM_SYNC_WORD = bytes.fromhex("eda1da01")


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
    with open(path, "rb") as head:
        if head.read(4) != LCM_SYNC_WORD:
            # lcm's reader would skip garbage looking for an event, which hides the cause
            raise LogError(f"not an LCM log: {path}")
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
                if count == 0:  # the sync word, then garbage: no event at all
                    raise LogError(f"not an LCM log: {path} ({error})") from error
                warnings.warn(
                    f"{path}: stopped at a corrupt event after {count} events "
                    f"({error}); using what came before",
                    stacklevel=2,
                )
                return
            if event is None:
                break
            count += 1
            # sync word, event number, timestamp, channel length, data length, then both
            position += 28 + len(event.channel.encode()) + len(event.data)
            yield event.channel, event.timestamp, event.data
        if count == 0:  # the sync word, then garbage: lcm's reader finds no event
            raise LogError(f"not an LCM log: {path} (no complete event in its {size} bytes)")
        if position < size:
            warnings.warn(
                f"{path}: {size - position} trailing bytes after event {count} "
                "are not a complete event (truncated log?); using what came before",
                stacklevel=2,
            )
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
            message = messages.decode(data)
            if message is None:
                result.skipped[f"undecodable:{channel}"] += 1
                continue
            result.messages.setdefault(channel, []).append(message)
    result.problems.extend(str(w.message) for w in caught)
    for problem in result.problems:
        warnings.warn(problem, stacklevel=2)
    return result


def _fields(cls) -> List[str]:
    """Scalar fields of an lcm-gen type, in declaration order."""
    return [name for name in cls.__slots__ if not name.startswith("num_")]


@dataclass
class Frames:
    """A log as tidy tables, one per channel the analysis uses; utime is sim time, us.

    - ``telemetry``: one row per robot per planner cycle (each robot of a NAV_TELEMETRY
      batch, or each message of an older log; wire.TELEMETRY_COLUMNS), plus
      ``sample_start`` and ``num_samples`` indexing ``samples``;
    - ``samples``: (n, 5) array of every planned trajectory, columns wire.SAMPLE_COLUMNS;
    - ``obstacles``: one row per obstacle a robot was planned around (``telemetry_row``,
      the index into ``telemetry``, then wire.OBSTACLE_COLUMNS); empty for older logs,
      None when read with ``obstacles=False``;
    - ``truth``: one row per robot per SIM_TRUTH frame (wire.TRUTH_COLUMNS);
    - ``task_events``, ``game_events``: one row per message, every field;
    - ``referee``: one row per change of the referee state (it is sent every frame).
    """

    path: Path
    telemetry: pd.DataFrame
    samples: np.ndarray
    truth: pd.DataFrame
    task_events: pd.DataFrame
    game_events: pd.DataFrame
    referee: pd.DataFrame
    skipped: Counter = field(default_factory=Counter)
    problems: List[str] = field(default_factory=list)
    events: int = 0
    bytes_read: int = 0
    obstacles: Optional[pd.DataFrame] = None
    # where ``truth`` comes from: "SIM_TRUTH", or "VISION" in a log without it
    truth_source: str = "SIM_TRUTH"


ANALYSIS_CHANNELS = ("NAV_TELEMETRY", "SIM_TRUTH", "TASK_EVENT", "GAME_EVENT", "REFEREE")


class _FrameBuilder:
    """The rows of read_frames, collected event by event."""

    def __init__(self, obstacles: bool = True):
        nb = messages.nbmsg
        self.generic = {
            "TASK_EVENT": nb.task_event_t,
            "GAME_EVENT": nb.game_event_t,
            "REFEREE": nb.referee_state_t,
        }
        self.prints = {name: cls._get_packed_fingerprint() for name, cls in self.generic.items()}
        self.tel_layouts = {
            nb.nav_telemetry_batch_t._get_packed_fingerprint(): wire.CURRENT,
            wire.PLAN_STATUS_TELEMETRY_FINGERPRINT: wire.PLAN_STATUS,
            wire.LEGACY_TELEMETRY_FINGERPRINT: wire.LEGACY,
        }
        self.truth_print = nb.sim_truth_t._get_packed_fingerprint()
        self.rows: Dict[str, list] = {name: [] for name in self.generic}
        self.tel_rows: list = []
        self.tel_counts: list = []
        self.tel_samples: list = []
        self.obstacles = obstacles
        self.obstacle_counts: list = []
        self.obstacle_raw: list = []
        self.truth_head: list = []
        self.truth_robots: list = []
        self.last_referee = None
        self.skipped: Counter = Counter()
        # VISION, decoded only when the log has no SIM_TRUTH (vision_truth.py)
        self.vision: list = []
        self.truth_from_vision = False

    def add(self, channel: str, data: bytes) -> None:
        """One event; raises struct.error or ValueError for a malformed one."""
        fingerprint = data[:8]
        layout = self.tel_layouts.get(fingerprint) if channel == "NAV_TELEMETRY" else None
        if layout is not None:
            self._add_telemetry(data, layout)
        elif channel == "SIM_TRUTH" and fingerprint == self.truth_print:
            utime, frame, count, raw = wire.decode_truth(data)
            self.truth_head.append((utime, frame, count))
            self.truth_robots.append(raw)
        elif channel == "REFEREE" and fingerprint == self.prints[channel]:
            self._add_referee(data)
        elif channel == "VISION":
            self.vision.append(data)
        elif channel in self.generic and fingerprint == self.prints[channel]:
            msg = self.generic[channel].decode(data)
            self.rows[channel].append(
                tuple(getattr(msg, f) for f in _fields(self.generic[channel]))
            )
        elif channel in IGNORED_CHANNELS:
            self.skipped[f"ignored:{channel}"] += 1
        elif channel in ANALYSIS_CHANNELS:
            self.skipped[f"wrong type:{channel}"] += 1
        else:
            self.skipped[f"unused:{channel}"] += 1

    def _add_telemetry(self, data: bytes, layout: str) -> None:
        robots = (
            wire.decode_batch(data) if layout == wire.CURRENT else wire.decode_single(data, layout)
        )
        if layout == wire.CURRENT and not wire.batch_consistent(data, robots):
            # no planner sends robots of another time or team in its batch: none is kept
            self.skipped["implausible:NAV_TELEMETRY"] += len(robots)
            return
        for row, count, raw, obstacles, obstacle_raw in robots:
            self.tel_rows.append(row)
            self.tel_counts.append(count)
            self.tel_samples.append(raw)
            if self.obstacles:
                self.obstacle_counts.append(obstacles)
                self.obstacle_raw.append(obstacle_raw)

    def _add_referee(self, data: bytes) -> None:
        # the state is sent every frame but changes rarely: keep the changes
        if data[16:] == self.last_referee:
            return
        cls = self.generic["REFEREE"]
        msg = cls.decode(data)
        if not plausible.referee_ok(
            msg.utime,
            msg.game_state,
            msg.state_since_utime,
            (
                msg.fouls_blue,
                msg.fouls_yellow,
                msg.yellow_cards_blue,
                msg.yellow_cards_yellow,
                msg.red_cards_blue,
                msg.red_cards_yellow,
                msg.command_counter,
            ),
        ):
            self.skipped["implausible:REFEREE"] += 1
            return
        self.last_referee = data[16:]
        self.rows["REFEREE"].append(tuple(getattr(msg, f) for f in _fields(cls)))

    def tables(self, path: Path, own_planners=None):
        """(telemetry, samples, obstacles, truth, {channel: table}); warns about what the
        plausibility masks dropped, and about the planner faults they kept."""
        from navbench.analysis import faults

        telemetry, samples, obstacles = wire.telemetry_table(
            self.tel_rows,
            self.tel_counts,
            self.tel_samples,
            self.skipped,
            own_planners,
            self.obstacle_counts if self.obstacles else None,
            self.obstacle_raw,
        )
        if self.skipped["planner_fault:NAV_TELEMETRY"]:
            warnings.warn(
                f"{path}: {self.skipped['planner_fault:NAV_TELEMETRY']} NAV_TELEMETRY "
                "cycle(s) of the run's own planners break a physical bound (planner "
                f"fault, kept and counted): {faults.describe_first(telemetry, samples)}",
                stacklevel=2,
            )
        truth = wire.truth_table(self.truth_head, self.truth_robots, self.skipped)
        if truth.empty and self.vision:
            rows = vision_truth.vision_rows(self.vision, self.skipped)
            truth = vision_truth.truth_from_vision(rows)
            self.truth_from_vision = True
            warnings.warn(f"{path}: {vision_truth.NO_TRUTH_NOTE}", stacklevel=2)
        elif self.vision:
            self.skipped["unused:VISION"] += len(self.vision)
        for channel in ("NAV_TELEMETRY", "NAV_TELEMETRY obstacle", "SIM_TRUTH", "REFEREE"):
            if self.skipped[f"implausible:{channel}"]:
                warnings.warn(
                    f"{path}: {self.skipped[f'implausible:{channel}']} {channel} "
                    "event(s) no process of the run could have sent (impossible "
                    "team, id, state, time or position) skipped",
                    stacklevel=2,
                )
        generic = {
            channel: pd.DataFrame(self.rows[channel], columns=_fields(cls))
            for channel, cls in self.generic.items()
        }
        return telemetry, samples, obstacles, truth, generic


def read_frames(path: Path, own_planners=None, obstacles: bool = True) -> Frames:
    """Streams `path` once into Frames. Other channels are counted and not decoded.
    `own_planners`: the run's (team, strategy) pairs (faults.own_planners), whose
    out-of-bounds cycles are planner faults rather than hostile input (plausible.py).
    `obstacles=False` leaves the obstacles out (Frames.obstacles is None), which the
    tables do not need.

    A truncated or corrupt tail gives the tables of the events before it, a warning and an
    entry in ``problems``; an event whose bytes are not the channel's type is skipped and
    counted in ``skipped``.
    """
    builder = _FrameBuilder(obstacles)
    skipped = builder.skipped
    events = size = 0
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        for channel, _recv_utime, data in iter_events(path):
            events += 1
            size += len(data)
            try:
                builder.add(channel, data)
            except (struct.error, ValueError) as error:
                skipped[f"malformed:{channel}"] += 1
                if skipped[f"malformed:{channel}"] == 1:
                    warnings.warn(
                        f"{path}: malformed {channel} event skipped ({error})", stacklevel=2
                    )
        telemetry, samples, obstacle_table, truth, tables = builder.tables(path, own_planners)
    problems = [str(w.message) for w in caught]
    for problem in problems:
        warnings.warn(problem, stacklevel=2)
    return Frames(
        Path(path),
        telemetry,
        samples,
        truth,
        tables["TASK_EVENT"],
        tables["GAME_EVENT"],
        tables["REFEREE"],
        skipped,
        problems,
        events,
        size,
        obstacle_table,
        "VISION" if builder.truth_from_vision else "SIM_TRUTH",
    )
