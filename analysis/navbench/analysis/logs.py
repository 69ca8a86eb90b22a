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

from navbench.analysis import messages, plausible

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
            message = messages.decode(data)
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


# ---------------------------------------------------------------------------------------
# Streaming reader into tidy tables (the analysis path)
# ---------------------------------------------------------------------------------------
#
# The analysis never keeps decoded message objects: every event is turned into one row (or
# a few) as it is read, so memory grows with the rows kept, not with Python objects. The two
# hot channels (NAV_TELEMETRY, SIM_TRUTH) have fast decoders that unpack the LCM wire format
# with struct/numpy directly; each checks itself against the lcm-gen decoder at import and
# is switched off (with the generic decoder used instead) if the layout ever differs.

# nav_telemetry_t fields in wire order (lcmtypes/nav_telemetry_t.lcm), samples excluded.
TELEMETRY_HEAD = ["utime", "vision_frame", "team", "robot_id", "task_id", "state"]
TELEMETRY_BODY = [
    "goal_x", "goal_y", "distance_to_goal", "estimated_time_to_goal", "elapsed_time",
    "vision_x", "vision_y", "vision_vx", "vision_vy",
    "filtered_x", "filtered_y", "filtered_vx", "filtered_vy",
    "predicted_x", "predicted_y", "predicted_vx", "predicted_vy",
    "reference_x", "reference_y", "reference_vx", "reference_vy",
    "expected_x", "expected_y", "position_error", "accumulated_position_error", "time_error",
    "old_goal_distance", "new_goal_distance", "command_vx", "command_vy", "command_omega",
    "planning_time_us"]
TELEMETRY_COLUMNS = TELEMETRY_HEAD + ["strategy", "plan_status"] + TELEMETRY_BODY
# The nav_telemetry_t before plan_status (logs of 2026-12-17 and earlier): read with the
# same columns, plan_status -1 ("not recorded").
LEGACY_TELEMETRY_FINGERPRINT = struct.pack(">q", -317397069333888977)
PLAN_STATUS_UNRECORDED = -1
SAMPLE_COLUMNS = ["t", "x", "y", "vx", "vy"]
TRUTH_COLUMNS = ["utime", "frame", "team", "id", "x", "y", "theta", "vx", "vy"]

_TELEM_HEAD = struct.Struct(">qqbhqb")
_TELEM_LEN = struct.Struct(">I")
_TELEM_STATUS = struct.Struct(">b")
_TELEM_BODY = struct.Struct(">" + "d" * (len(TELEMETRY_BODY) - 1) + "qh")
_TRUTH_HEAD = struct.Struct(">qqh")
_ROBOT_DTYPE = np.dtype([("team", "i1"), ("id", ">i2"), ("x", ">f8"), ("y", ">f8"),
                         ("theta", ">f8"), ("vx", ">f8"), ("vy", ">f8"), ("omega", ">f8"),
                         ("tilt", ">f8")])
_BALL_BYTES = 6 * 8  # ball_state_t: x, y, z, vx, vy, vz


def _fast_telemetry(data: bytes, legacy: bool = False):
    """(row tuple in TELEMETRY_COLUMNS order, sample count, samples' raw big-endian bytes).
    `legacy`: the layout before plan_status."""
    off = 8
    head = _TELEM_HEAD.unpack_from(data, off)
    off += _TELEM_HEAD.size
    (length,) = _TELEM_LEN.unpack_from(data, off)
    off += 4
    strategy = data[off:off + length - 1].decode("utf-8", "replace")
    off += length
    status = PLAN_STATUS_UNRECORDED
    if not legacy:
        (status,) = _TELEM_STATUS.unpack_from(data, off)
        off += 1
    body = _TELEM_BODY.unpack_from(data, off)
    off += _TELEM_BODY.size
    count = body[-1]
    raw = data[off:off + 40 * count]
    # A negative or too large count (a malformed event) must not shift every later row;
    # nor may a message cut short or padded: a planner's has exactly its declared length.
    if count < 0 or len(data) != off + 40 * count or length < 1:
        raise ValueError(f"NAV_TELEMETRY claims {count} samples in {len(data)} bytes, "
                         f"which hold {(len(data) - off) / 40:g}")
    return head + (strategy, status) + body[:-1], count, raw


def _slow_telemetry(data: bytes):
    msg = messages.nbmsg.nav_telemetry_t.decode(data)
    row = tuple(getattr(msg, name) for name in TELEMETRY_COLUMNS)
    samples = np.array([[s.t, s.x, s.y, s.vx, s.vy] for s in msg.samples],
                       dtype=">f8").reshape(-1, 5)
    return row, len(samples), samples.tobytes()


def _fast_truth(data: bytes):
    """(utime, frame, count, robots' raw bytes in _ROBOT_DTYPE layout) from SIM_TRUTH."""
    utime, frame, count = _TRUTH_HEAD.unpack_from(data, 8)
    start = 8 + _TRUTH_HEAD.size
    raw = data[start:start + count * _ROBOT_DTYPE.itemsize]
    # robots, then the ball: a message cut inside the ball is as malformed as one cut
    # inside the robots
    if count < 0 or len(data) != start + count * _ROBOT_DTYPE.itemsize + _BALL_BYTES:
        raise ValueError(f"SIM_TRUTH claims {count} robots in {len(data)} bytes, which "
                         f"hold {(len(data) - start - _BALL_BYTES) / _ROBOT_DTYPE.itemsize:g}")
    return utime, frame, count, raw


def _slow_truth(data: bytes):
    msg = messages.nbmsg.sim_truth_t.decode(data)
    robots = np.array([(r.team, r.id, r.x, r.y, r.theta, r.vx, r.vy, r.omega, r.tilt)
                       for r in msg.robots], dtype=_ROBOT_DTYPE)
    return msg.utime, msg.frame_number, len(robots), robots.tobytes()


def _self_check() -> Tuple[bool, bool]:
    """True for each fast decoder that agrees with lcm-gen on a message with distinct fields."""
    nb = messages.nbmsg
    tel = nb.nav_telemetry_t()
    for k, name in enumerate(TELEMETRY_COLUMNS):
        if name not in ("strategy", "plan_status"):
            setattr(tel, name, k + 1 if name in TELEMETRY_HEAD or name == "planning_time_us"
                    else 0.5 + k)
    tel.strategy = "check"
    tel.plan_status = 3
    sample = nb.trajectory_sample_t()
    sample.t, sample.x, sample.y, sample.vx, sample.vy = 0.1, 0.2, 0.3, 0.4, 0.5
    tel.samples = [sample, sample]
    tel.num_samples = 2
    try:
        fast_ok = _fast_telemetry(tel.encode()) == _slow_telemetry(tel.encode())
    except (struct.error, ValueError):
        fast_ok = False
    truth = nb.sim_truth_t()
    robot = nb.robot_state_t()
    robot.team, robot.id, robot.x, robot.y, robot.theta = 1, 7, 1.5, -2.5, 0.25
    robot.vx, robot.vy, robot.omega, robot.tilt = 0.75, -0.125, 3.0, 0.0625
    truth.utime, truth.frame_number, truth.robots, truth.num_robots = 99, 3, [robot], 1
    try:
        a, b = _fast_truth(truth.encode()), _slow_truth(truth.encode())
        truth_ok = a == b
    except (struct.error, ValueError):
        truth_ok = False
    return fast_ok, truth_ok


_FAST_TELEMETRY, _FAST_TRUTH = _self_check()
_decode_telemetry = _fast_telemetry if _FAST_TELEMETRY else _slow_telemetry
_decode_truth = _fast_truth if _FAST_TRUTH else _slow_truth


def _fields(cls) -> List[str]:
    """Scalar fields of an lcm-gen type, in declaration order."""
    return [name for name in cls.__slots__ if not name.startswith("num_")]


@dataclass
class Frames:
    """A log as tidy tables, one per channel the analysis uses; utime is sim time, us.

    - ``telemetry``: one row per NAV_TELEMETRY message (TELEMETRY_COLUMNS), plus
      ``sample_start`` and ``num_samples`` indexing ``samples``;
    - ``samples``: (n, 5) array of every planned trajectory, columns SAMPLE_COLUMNS;
    - ``truth``: one row per robot per SIM_TRUTH frame (TRUTH_COLUMNS);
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


ANALYSIS_CHANNELS = ("NAV_TELEMETRY", "SIM_TRUTH", "TASK_EVENT", "GAME_EVENT", "REFEREE")


def read_frames(path: Path) -> Frames:
    """Streams `path` once into Frames. Other channels are counted and not decoded.

    A truncated or corrupt tail gives the tables of the events before it, a warning and an
    entry in ``problems``; an event whose bytes are not the channel's type is skipped and
    counted in ``skipped``.
    """
    nb = messages.nbmsg
    generic = {"TASK_EVENT": nb.task_event_t, "GAME_EVENT": nb.game_event_t,
               "REFEREE": nb.referee_state_t}
    prints = {name: cls._get_packed_fingerprint() for name, cls in generic.items()}
    tel_print = nb.nav_telemetry_t._get_packed_fingerprint()
    truth_print = nb.sim_truth_t._get_packed_fingerprint()
    rows: Dict[str, list] = {name: [] for name in generic}
    tel_rows: list = []
    tel_samples: list = []
    tel_counts: list = []
    last_referee = None
    truth_head: list = []
    truth_robots: list = []
    skipped: Counter = Counter()
    events = 0
    size = 0
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        for channel, _recv_utime, data in iter_events(path):
            events += 1
            size += len(data)
            fingerprint = data[:8]
            try:
                if channel == "NAV_TELEMETRY" and fingerprint in (tel_print,
                                                                  LEGACY_TELEMETRY_FINGERPRINT):
                    if fingerprint == tel_print:
                        row, count, raw = _decode_telemetry(data)
                    else:
                        row, count, raw = _fast_telemetry(data, legacy=True)
                    tel_rows.append(row)
                    tel_counts.append(count)
                    tel_samples.append(raw)
                elif channel == "SIM_TRUTH" and fingerprint == truth_print:
                    utime, frame, count, raw = _decode_truth(data)
                    truth_head.append((utime, frame, count))
                    truth_robots.append(raw)
                elif channel == "REFEREE" and fingerprint == prints[channel]:
                    # the state is sent every frame but changes rarely: keep the changes
                    if data[16:] != last_referee:
                        msg = generic[channel].decode(data)
                        if not plausible.referee_ok(
                                msg.utime, msg.game_state, msg.state_since_utime,
                                (msg.fouls_blue, msg.fouls_yellow, msg.yellow_cards_blue,
                                 msg.yellow_cards_yellow, msg.red_cards_blue,
                                 msg.red_cards_yellow, msg.command_counter)):
                            skipped["implausible:REFEREE"] += 1
                            continue
                        last_referee = data[16:]
                        rows[channel].append(tuple(getattr(msg, f)
                                                   for f in _fields(generic[channel])))
                elif channel in generic and fingerprint == prints[channel]:
                    msg = generic[channel].decode(data)
                    rows[channel].append(tuple(getattr(msg, f)
                                               for f in _fields(generic[channel])))
                elif channel in IGNORED_CHANNELS:
                    skipped[f"ignored:{channel}"] += 1
                elif channel in ANALYSIS_CHANNELS:
                    skipped[f"wrong type:{channel}"] += 1
                else:
                    skipped[f"unused:{channel}"] += 1
            except (struct.error, ValueError) as error:
                skipped[f"malformed:{channel}"] += 1
                if skipped[f"malformed:{channel}"] == 1:
                    warnings.warn(f"{path}: malformed {channel} event skipped ({error})")
        telemetry, samples = _telemetry_table(tel_rows, tel_counts, tel_samples, skipped)
        truth = _truth_table(truth_head, truth_robots, skipped)
        for channel in ("NAV_TELEMETRY", "SIM_TRUTH", "REFEREE"):
            if skipped[f"implausible:{channel}"]:
                warnings.warn(f"{path}: {skipped[f'implausible:{channel}']} {channel} "
                              "event(s) no process of the run could have sent (impossible "
                              "team, id, state, time or position) skipped")
    problems = [str(w.message) for w in caught]
    for problem in problems:
        warnings.warn(problem, stacklevel=2)
    tables = {channel: pd.DataFrame(rows[channel], columns=_fields(cls))
              for channel, cls in generic.items()}
    return Frames(Path(path), telemetry, samples, truth, tables["TASK_EVENT"],
                  tables["GAME_EVENT"], tables["REFEREE"], skipped, problems, events, size)


def _with_sample_index(telemetry: pd.DataFrame, counts: np.ndarray) -> pd.DataFrame:
    telemetry["num_samples"] = counts
    telemetry["sample_start"] = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int64) \
        if len(counts) else np.zeros(0, dtype=np.int64)
    return telemetry


def _telemetry_table(rows: list, counts: list, raw: list,
                     skipped: Counter) -> Tuple[pd.DataFrame, np.ndarray]:
    """The telemetry table and its samples, without the rows no planner could have sent."""
    telemetry = _with_sample_index(pd.DataFrame(rows, columns=TELEMETRY_COLUMNS),
                                   np.array(counts, dtype=np.int64))
    samples = np.frombuffer(b"".join(raw), dtype=">f8").astype(np.float64).reshape(-1, 5)
    keep = plausible.telemetry_mask(telemetry, samples)
    if keep.all():
        return telemetry, samples
    skipped["implausible:NAV_TELEMETRY"] += int((~keep).sum())
    kept = telemetry[keep]
    sample_rows = np.concatenate(
        [np.arange(start, start + count) for start, count in
         zip(kept["sample_start"].to_numpy(), kept["num_samples"].to_numpy())] or
        [np.zeros(0, dtype=np.int64)])
    telemetry = _with_sample_index(kept.reset_index(drop=True),
                                   kept["num_samples"].to_numpy())
    return telemetry, samples[sample_rows]


def _truth_table(head_rows: list, raw: list, skipped: Counter) -> pd.DataFrame:
    """One row per robot per SIM_TRUTH frame, without the frames the simulator could not
    have sent."""
    if not raw:
        return pd.DataFrame({name: pd.Series(dtype=float) for name in TRUTH_COLUMNS})
    robots = np.frombuffer(b"".join(raw), dtype=_ROBOT_DTYPE)
    head = np.array(head_rows, dtype=np.int64).reshape(-1, 3)
    truth = pd.DataFrame({
        "utime": np.repeat(head[:, 0], head[:, 2]),
        "frame": np.repeat(head[:, 1], head[:, 2]),
        "team": robots["team"].astype(np.int8), "id": robots["id"].astype(np.int16),
        **{name: robots[name].astype(np.float64) for name in ("x", "y", "theta", "vx", "vy")}})
    keep = plausible.truth_frame_mask(head[:, 0], head[:, 1], head[:, 2], truth)
    if keep.all():
        return truth
    skipped["implausible:SIM_TRUTH"] += int((~keep).sum())
    return truth[np.repeat(keep, head[:, 2])].reset_index(drop=True)
