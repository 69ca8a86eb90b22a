"""Hostile messages for ``navbench fuzz`` (fuzz.py publishes them).

The fuzzer publishes, on every channel a navbench process subscribes to, messages that a
correct node must reject without changing what it does:

- ``random_bytes``: noise of random length;
- ``truncated``: a plausible message of the channel's type, cut short;
- ``wrong_fingerprint``: a plausible message whose 8-byte type hash is wrong, or a valid
  message of another type on the channel;
- ``huge_array``: a plausible message whose array length (or string length) says 32767,
  -1 or -32768 while the bytes behind it are missing;
- ``nan_inf``, ``unknown_id``, ``negative_time``, ``out_of_field``: messages that decode but
  carry NaN/inf numbers, robot ids/teams/participants no run has, negative sim times or
  positions kilometres off the field.

What "hostile" does NOT mean: a well-formed message that a real process could have sent
(a NAV_TASK for a robot of the run, a SIM_CONTROL placement inside the field, a SYNC naming
a participant for the current frame). LCM has no authentication, so such a message is
indistinguishable from the real one and is allowed to change the run; see
docs/reliability.md.

Messages are generated from one seeded ``random.Random``, so a fuzz campaign is
reproducible (up to the interleaving with the run, which the bus decides).
"""

from __future__ import annotations

import math
import random
import struct
from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence

UNDECODABLE_KINDS = ("random_bytes", "truncated", "wrong_fingerprint", "huge_array")
INVALID_VALUE_KINDS = ("nan_inf", "unknown_id", "negative_time", "out_of_field")
KINDS = UNDECODABLE_KINDS + INVALID_VALUE_KINDS

# Every channel some navbench process subscribes to -> its type (docs/lcm_channels.md).
CHANNEL_TYPES: Dict[str, str] = {
    "VISION": "vision_frame_t",
    "SIM_TRUTH": "sim_truth_t",
    "SYNC": "sync_t",
    "PROCESS_STATUS": "process_status_t",
    "COMMANDS_BLUE": "team_commands_t",
    "COMMANDS_YELLOW": "team_commands_t",
    "SIM_CONTROL": "sim_control_t",
    "NAV_TASK": "nav_task_t",
    "NAV_TELEMETRY": "nav_telemetry_batch_t",
    "REFEREE": "referee_state_t",
    "REFEREE_COMMAND": "referee_command_t",
}

# Values no run uses: teams are 0 (blue) and 1 (yellow), ids 0..15 in division B.
UNKNOWN_TEAM = 7
UNKNOWN_ID = 999
FAR_M = 1.0e6
NEGATIVE_UTIME = -1_000_000
# The participant name hostile PROCESS_STATUS and SYNC messages carry; no run has it.
FUZZ_PARTICIPANT = "navbench-fuzz"


def _bad_float(rng: random.Random) -> float:
    return rng.choice([math.nan, math.inf, -math.inf])


@dataclass
class Message:
    channel: str
    kind: str
    data: bytes


# The float fields that nan_inf spoils, and the position fields that out_of_field moves.
NOT_FINITE_NAMES = (
    "x",
    "y",
    "theta",
    "vx",
    "vy",
    "omega",
    "target_x",
    "target_y",
    "ball_x",
    "ball_y",
    "max_speed",
    "vision_x",
    "vision_y",
    "goal_x",
    "goal_y",
)
OUT_OF_FIELD_NAMES = (
    "x",
    "y",
    "target_x",
    "target_y",
    "ball_x",
    "ball_y",
    "vision_x",
    "vision_y",
    "goal_x",
    "goal_y",
)


def _unknown_ids(msg):
    """Every team and robot id of the message unknown, every enum out of range."""
    for item in _items(msg):
        if hasattr(item, "team"):
            item.team = UNKNOWN_TEAM
        if hasattr(item, "id"):
            item.id = UNKNOWN_ID
    for name, value in (
        ("team", UNKNOWN_TEAM),
        ("robot_id", UNKNOWN_ID),
        ("command", 99),
        ("game_state", 99),
        ("state", 99),
        ("action", 99),
    ):
        if hasattr(msg, name):
            setattr(msg, name, value)
    return msg


class Generator:
    """Hostile payloads for each channel and kind, from one seeded generator."""

    def __init__(self, seed: int, channels: Sequence[str], kinds: Sequence[str]):
        self.rng = random.Random(seed)
        from navbench.analysis import messages

        self.nbmsg = messages.nbmsg
        self.types = messages.all_types()
        unknown = [c for c in channels if c not in CHANNEL_TYPES]
        if unknown:
            raise ValueError(
                f"no type known for channel(s) {unknown}; " f"known: {sorted(CHANNEL_TYPES)}"
            )
        bad = [k for k in kinds if k not in KINDS]
        if bad:
            raise ValueError(f"unknown fuzz kind(s) {bad}; known: {list(KINDS)}")
        self.channels = list(channels)
        self.kinds = list(kinds)
        self.fingerprints = {cls._get_packed_fingerprint() for cls in self.types.values()}

    # -- plausible messages, the base every hostile one is made from ------------------------
    def plausible(self, type_name: str, count: int = 2):
        """A message of `type_name` a run could have sent (count: array lengths)."""
        msg = self.types[type_name]()
        t = self.rng.randrange(0, 60_000_000)
        fill = getattr(self, f"_fill_{type_name}", None)
        if fill is not None:
            fill(msg, t, count)
        return msg

    def _fill_vision_frame_t(self, msg, t: int, count: int) -> None:
        rng = self.rng
        msg.utime, msg.frame_number = t, rng.randrange(1, 5000)
        for i in range(count):
            det = self.types["robot_detection_t"]()
            det.team, det.id = i % 2, i
            det.x, det.y, det.theta = rng.uniform(-4, 4), rng.uniform(-3, 3), 0.5
            det.confidence = 1.0
            msg.robots.append(det)
        msg.num_robots = len(msg.robots)

    def _fill_sim_truth_t(self, msg, t: int, count: int) -> None:
        rng = self.rng
        msg.utime, msg.frame_number = t, rng.randrange(1, 5000)
        for i in range(count):
            st = self.types["robot_state_t"]()
            st.team, st.id = i % 2, i
            st.x, st.y = rng.uniform(-4, 4), rng.uniform(-3, 3)
            msg.robots.append(st)
        msg.num_robots = len(msg.robots)

    def _fill_sync_t(self, msg, t: int, count: int) -> None:
        msg.utime, msg.frame_number = t, self.rng.randrange(1, 5000)
        msg.participant = FUZZ_PARTICIPANT

    def _fill_process_status_t(self, msg, t: int, count: int) -> None:
        msg.utime, msg.participant, msg.state = t, FUZZ_PARTICIPANT, 1
        msg.version, msg.config_hash, msg.pid, msg.detail = "0", "0", 1, "fuzz"
        msg.counter_names = [f"c{i}" for i in range(count)]
        msg.counter_values = list(range(count))
        msg.num_counters = count

    def _fill_team_commands_t(self, msg, t: int, count: int) -> None:
        rng = self.rng
        msg.utime = t
        for i in range(count):
            cmd = self.types["robot_command_t"]()
            cmd.id, cmd.vx, cmd.vy = i, rng.uniform(-1, 1), rng.uniform(-1, 1)
            msg.commands.append(cmd)
        msg.num_commands = len(msg.commands)

    def _fill_sim_control_t(self, msg, t: int, count: int) -> None:
        rng = self.rng
        msg.utime, msg.seq, msg.realism = t, rng.randrange(1, 1000), ""
        for i in range(count):
            pl = self.types["robot_placement_t"]()
            pl.team, pl.id, pl.present = i % 2, i, True
            pl.x, pl.y = rng.uniform(-4, 4), rng.uniform(-3, 3)
            msg.placements.append(pl)
        msg.num_placements = len(msg.placements)

    def _fill_nav_task_t(self, msg, t: int, count: int) -> None:
        # Robot 15: a valid SSL id but no robot of a division B run. The planner answers
        # a corrupt task for a robot of the run by stopping that robot (a deliberate
        # fail-safe), which is an effect, so the value kinds aim elsewhere.
        rng = self.rng
        msg.utime, msg.task_id, msg.action = t, rng.randrange(1, 10**6), 0
        msg.team, msg.robot_id = 0, 15
        msg.target_x, msg.target_y, msg.max_speed = rng.uniform(-4, 4), rng.uniform(-3, 3), 1.0

    def _fill_nav_telemetry_t(self, msg, t: int, count: int) -> None:
        msg.utime, msg.vision_frame, msg.task_id, msg.strategy = t, 1, 1, "fuzz"
        for _ in range(count):
            msg.samples.append(self.types["trajectory_sample_t"]())
        msg.num_samples = len(msg.samples)

    def _fill_nav_telemetry_batch_t(self, msg, t: int, count: int) -> None:
        # `count` robots of team blue at the batch's time, each with two samples
        msg.utime, msg.vision_frame, msg.team = t, 1, 0
        for i in range(count):
            robot = self.types["nav_telemetry_t"]()
            self._fill_nav_telemetry_t(robot, t, 2)
            robot.robot_id = i
            msg.robots.append(robot)
        msg.num_robots = len(msg.robots)

    def _fill_referee_state_t(self, msg, t: int, count: int) -> None:
        msg.utime, msg.game_state, msg.state_since_utime = t, 2, 0

    def _fill_referee_command_t(self, msg, t: int, count: int) -> None:
        msg.utime, msg.command = t, 2

    # -- hostile variants -----------------------------------------------------------------
    def invalid(self, type_name: str, kind: str):
        """A decodable message of `type_name` whose values are invalid in the way `kind` says."""
        msg = self.plausible(type_name)
        if kind == "negative_time":
            return self._negative_time(msg)
        if kind == "unknown_id":
            return _unknown_ids(msg)
        # nan_inf / out_of_field: every float position (and velocity) of the message
        if self._spoil_floats(msg, kind) == 0:
            # no float (or no position) to spoil, e.g. SYNC or COMMANDS for out_of_field:
            # the message would be a valid one, so it gets an impossible time instead
            return self.invalid(type_name, "negative_time")
        return msg

    def _negative_time(self, msg):
        for name in ("utime", "frame_number", "state_since_utime", "vision_frame"):
            if hasattr(msg, name):
                bad = NEGATIVE_UTIME if name.endswith("utime") else -self.rng.randrange(1, 100)
                setattr(msg, name, bad)
        return msg

    def _spoil_floats(self, msg, kind: str) -> int:
        """Sets the message's float fields named for `kind` to NaN/inf or far away; how many."""
        rng = self.rng
        names = OUT_OF_FIELD_NAMES if kind == "out_of_field" else NOT_FINITE_NAMES
        spoiled = 0
        for item in [msg, *_items(msg)]:
            for name in names:
                if hasattr(item, name) and isinstance(getattr(item, name), float):
                    setattr(
                        item,
                        name,
                        _bad_float(rng) if kind == "nan_inf" else rng.choice([FAR_M, -FAR_M]),
                    )
                    spoiled += 1
        return spoiled

    def undecodable(self, type_name: str, kind: str) -> bytes:
        rng = self.rng
        if kind == "random_bytes":
            return bytes(rng.getrandbits(8) for _ in range(rng.randrange(0, 300)))
        valid = self.plausible(type_name).encode()
        if kind == "truncated":
            return valid[: rng.randrange(0, len(valid))]
        if kind == "wrong_fingerprint":
            if rng.random() < 0.5:
                other = rng.choice([n for n in CHANNEL_TYPES.values() if n != type_name])
                return self.plausible(other).encode()
            while True:
                fp = bytes(rng.getrandbits(8) for _ in range(8))
                if fp not in self.fingerprints:
                    return fp + valid[8:]
        if kind == "huge_array":
            offset = _length_offset(self, type_name)
            if offset is None:
                # no array or string: a length beyond the buffer is what "huge" can mean
                return valid[:-1]
            base = self.plausible(type_name, count=0).encode()
            width = 2 if type_name != "sync_t" else 4
            huge = (
                rng.choice([32767, -1, -32768])
                if width == 2
                else rng.choice([2**31 - 1, -1, 2**20])
            )
            packed = struct.pack(">h" if width == 2 else ">i", huge)
            return base[:offset] + packed + base[offset + width :]
        raise ValueError(kind)

    def next(self) -> Message:
        channel = self.rng.choice(self.channels)
        kind = self.rng.choice(self.kinds)
        type_name = CHANNEL_TYPES[channel]
        if kind in UNDECODABLE_KINDS:
            return Message(channel, kind, self.undecodable(type_name, kind))
        return Message(channel, kind, self.invalid(type_name, kind).encode())


def _items(msg) -> List:
    out = []
    for name in ("robots", "commands", "placements", "balls", "samples"):
        out.extend(getattr(msg, name, []) or [])
    return out


_OFFSETS: Dict[str, Optional[int]] = {}


def _length_offset(gen: Generator, type_name: str) -> Optional[int]:
    """Byte offset of the first array length (int16) or, for sync_t, of the string length."""
    if type_name in _OFFSETS:
        return _OFFSETS[type_name]
    offset: Optional[int] = None
    if type_name == "sync_t":
        offset = 8 + 8 + 8  # fingerprint, utime, frame_number; then the string's int32 length
    else:
        # Same random draws for both, and none consumed: the campaign stays reproducible.
        state = gen.rng.getstate()
        empty = gen.plausible(type_name, count=0)
        gen.rng.setstate(state)
        one = gen.plausible(type_name, count=1)
        gen.rng.setstate(state)
        a, b = empty.encode(), one.encode()
        diff = next((i for i in range(min(len(a), len(b))) if a[i] != b[i]), None)
        # the lengths are big-endian int16: 0x0000 -> 0x0001 differs in the low byte
        if diff is not None and diff >= 9:
            offset = diff - 1
    _OFFSETS[type_name] = offset
    return offset
