"""``navbench fuzz``: hostile traffic on a run's bus, at a bounded rate for a bounded count.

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

import argparse
import json
import math
import random
import struct
import sys
import time
from collections import Counter
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Optional, Sequence, Tuple

from navbench import plausible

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
    "NAV_TELEMETRY": "nav_telemetry_t",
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


def _nbmsg():
    from navbench import msgs

    return msgs.nbmsg, msgs.all_types()


def _bad_float(rng: random.Random) -> float:
    return rng.choice([math.nan, math.inf, -math.inf])


@dataclass
class Message:
    channel: str
    kind: str
    data: bytes


class Generator:
    """Hostile payloads for each channel and kind, from one seeded generator."""

    def __init__(self, seed: int, channels: Sequence[str], kinds: Sequence[str]):
        self.rng = random.Random(seed)
        _, self.types = _nbmsg()
        unknown = [c for c in channels if c not in CHANNEL_TYPES]
        if unknown:
            raise ValueError(f"no type known for channel(s) {unknown}; "
                             f"known: {sorted(CHANNEL_TYPES)}")
        bad = [k for k in kinds if k not in KINDS]
        if bad:
            raise ValueError(f"unknown fuzz kind(s) {bad}; known: {list(KINDS)}")
        self.channels = list(channels)
        self.kinds = list(kinds)
        self.fingerprints = {cls._get_packed_fingerprint() for cls in self.types.values()}

    # -- plausible messages, the base every hostile one is made from ------------------------
    def plausible(self, type_name: str, count: int = 2):
        """A message of `type_name` a run could have sent (count: array lengths)."""
        rng = self.rng
        cls = self.types[type_name]
        msg = cls()
        t = rng.randrange(0, 60_000_000)
        if type_name == "vision_frame_t":
            msg.utime, msg.frame_number = t, rng.randrange(1, 5000)
            for i in range(count):
                det = self.types["robot_detection_t"]()
                det.team, det.id = i % 2, i
                det.x, det.y, det.theta = rng.uniform(-4, 4), rng.uniform(-3, 3), 0.5
                det.confidence = 1.0
                msg.robots.append(det)
            msg.num_robots = len(msg.robots)
        elif type_name == "sim_truth_t":
            msg.utime, msg.frame_number = t, rng.randrange(1, 5000)
            for i in range(count):
                st = self.types["robot_state_t"]()
                st.team, st.id = i % 2, i
                st.x, st.y = rng.uniform(-4, 4), rng.uniform(-3, 3)
                msg.robots.append(st)
            msg.num_robots = len(msg.robots)
        elif type_name == "sync_t":
            msg.utime, msg.frame_number, msg.participant = t, rng.randrange(1, 5000), FUZZ_PARTICIPANT
        elif type_name == "process_status_t":
            msg.utime, msg.participant, msg.state = t, FUZZ_PARTICIPANT, 1
            msg.version, msg.config_hash, msg.pid, msg.detail = "0", "0", 1, "fuzz"
            msg.counter_names = [f"c{i}" for i in range(count)]
            msg.counter_values = list(range(count))
            msg.num_counters = count
        elif type_name == "team_commands_t":
            msg.utime = t
            for i in range(count):
                cmd = self.types["robot_command_t"]()
                cmd.id, cmd.vx, cmd.vy = i, rng.uniform(-1, 1), rng.uniform(-1, 1)
                msg.commands.append(cmd)
            msg.num_commands = len(msg.commands)
        elif type_name == "sim_control_t":
            msg.utime, msg.seq, msg.realism = t, rng.randrange(1, 1000), ""
            for i in range(count):
                pl = self.types["robot_placement_t"]()
                pl.team, pl.id, pl.present = i % 2, i, True
                pl.x, pl.y = rng.uniform(-4, 4), rng.uniform(-3, 3)
                msg.placements.append(pl)
            msg.num_placements = len(msg.placements)
        elif type_name == "nav_task_t":
            # Robot 15: a valid SSL id but no robot of a division B run. The planner answers
            # a corrupt task for a robot of the run by stopping that robot (a deliberate
            # fail-safe), which is an effect, so the value kinds aim elsewhere.
            msg.utime, msg.task_id, msg.action = t, rng.randrange(1, 10**6), 0
            msg.team, msg.robot_id = 0, 15
            msg.target_x, msg.target_y, msg.max_speed = rng.uniform(-4, 4), rng.uniform(-3, 3), 1.0
        elif type_name == "nav_telemetry_t":
            msg.utime, msg.vision_frame, msg.task_id, msg.strategy = t, 1, 1, "fuzz"
            for _ in range(count):
                msg.samples.append(self.types["trajectory_sample_t"]())
            msg.num_samples = len(msg.samples)
        elif type_name == "referee_state_t":
            msg.utime, msg.game_state, msg.state_since_utime = t, 2, 0
        elif type_name == "referee_command_t":
            msg.utime, msg.command = t, 2
        return msg

    # -- hostile variants -----------------------------------------------------------------
    def invalid(self, type_name: str, kind: str):
        """A decodable message of `type_name` whose values are invalid in the way `kind` says."""
        rng = self.rng
        msg = self.plausible(type_name)
        if kind == "negative_time":
            for name in ("utime", "frame_number", "state_since_utime", "vision_frame"):
                if hasattr(msg, name):
                    setattr(msg, name, NEGATIVE_UTIME if name.endswith("utime") else -rng.randrange(1, 100))
            return msg
        if kind == "unknown_id":
            for item in _items(msg):
                if hasattr(item, "team"):
                    item.team = UNKNOWN_TEAM
                if hasattr(item, "id"):
                    item.id = UNKNOWN_ID
            for name, value in (("team", UNKNOWN_TEAM), ("robot_id", UNKNOWN_ID),
                                ("command", 99), ("game_state", 99), ("state", 99),
                                ("action", 99)):
                if hasattr(msg, name):
                    setattr(msg, name, value)
            return msg
        # nan_inf / out_of_field: every float position (and velocity) of the message
        value = (lambda: _bad_float(rng)) if kind == "nan_inf" else \
            (lambda: rng.choice([FAR_M, -FAR_M]))
        names = ("x", "y", "theta", "vx", "vy", "omega", "target_x", "target_y", "ball_x",
                 "ball_y", "max_speed", "vision_x", "vision_y", "goal_x", "goal_y")
        if kind == "out_of_field":
            names = ("x", "y", "target_x", "target_y", "ball_x", "ball_y", "vision_x",
                     "vision_y", "goal_x", "goal_y")
        spoiled = 0
        for item in [msg, *_items(msg)]:
            for name in names:
                if hasattr(item, name) and isinstance(getattr(item, name), float):
                    setattr(item, name, value())
                    spoiled += 1
        if spoiled == 0:
            # no float (or no position) to spoil, e.g. SYNC or COMMANDS for out_of_field:
            # the message would be a valid one, so it gets an impossible time instead
            return self.invalid(type_name, "negative_time")
        return msg

    def undecodable(self, type_name: str, kind: str) -> bytes:
        rng = self.rng
        if kind == "random_bytes":
            return bytes(rng.getrandbits(8) for _ in range(rng.randrange(0, 300)))
        valid = self.plausible(type_name).encode()
        if kind == "truncated":
            return valid[:rng.randrange(0, len(valid))]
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
            huge = rng.choice([32767, -1, -32768]) if width == 2 else \
                rng.choice([2**31 - 1, -1, 2**20])
            packed = struct.pack(">h" if width == 2 else ">i", huge)
            return base[:offset] + packed + base[offset + width:]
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


@dataclass
class FuzzResult:
    sent: int = 0
    by_kind: Counter = field(default_factory=Counter)
    by_channel: Counter = field(default_factory=Counter)
    started_with_run: bool = False
    sim_stopped_before_done: bool = False
    frames_seen: int = 0
    wall_s: float = 0.0

    def to_json(self) -> Dict:
        return {"sent": self.sent, "by_kind": dict(self.by_kind),
                "by_channel": dict(self.by_channel),
                "started_with_run": self.started_with_run,
                "sim_stopped_before_done": self.sim_stopped_before_done,
                "frames_seen": self.frames_seen,
                "wall_s": round(self.wall_s, 3)}


def fuzz(url: str = "", count: int = 10_000, rate_hz: float = 5000.0, duration_s: float = 60.0,
         seed: int = 1, channels: Sequence[str] = tuple(CHANNEL_TYPES),
         kinds: Sequence[str] = KINDS, wait_for_sim_s: float = 0.0, per_frame: int = 0,
         stop: Optional[Callable[[], bool]] = None,
         on_ready: Optional[Callable[[], None]] = None, lockstep: str = "") -> FuzzResult:
    """Publishes up to `count` hostile messages at most `rate_hz`, for at most `duration_s`.

    wait_for_sim_s > 0: first waits (at most that long) for the first PROCESS_STATUS of a
    navbench process (participants announce READY every 100 ms before the first frame), and
    stops early when the simulator announces STOPPING/FAILED, so that the traffic lands
    inside a run: in its READY handshake and its frames. per_frame > 0: at most that many
    messages per simulator frame seen (and never more than rate_hz). lockstep NAME (with
    per_frame): take part in the run's lockstep under that name (the simulator must list
    it): exactly per_frame messages go out during each frame, before this fuzzer's SYNC, so
    the flood per frame does not depend on how fast the run or this process is. Must run on
    a private bus (python -m navbench.bus run -- ...).
    """
    import lcm

    if count <= 0 or rate_hz <= 0 or duration_s <= 0:
        raise ValueError("count, rate and duration must be positive")
    gen = Generator(seed, channels, kinds)
    # Generated up front: making a message costs far more than publishing it, and a demo
    # run lasts only a few seconds of wall time.
    batch = [gen.next() for _ in range(count)]
    nbmsg, _ = _nbmsg()
    lc = lcm.LCM(url) if url else lcm.LCM()
    result = FuzzResult()
    state = {"frame": False, "sim_gone": False, "frames": 0, "last_frame": -1}

    def on_truth(_channel, data):
        # Only the simulator's frames count, not our own hostile ones: those never pass
        # this check (each carries an impossible value), and a real frame number only grows.
        try:
            msg = nbmsg.sim_truth_t.decode(data)
        except Exception:  # noqa: BLE001
            return
        if plausible.truth_message_ok(msg) and msg.frame_number > state["last_frame"]:
            state["last_frame"] = msg.frame_number
            state["frames"] += 1

    def on_first(_channel, data):
        try:
            msg = nbmsg.process_status_t.decode(data)
        except Exception:  # noqa: BLE001 - only a real, decodable status counts
            return
        if msg.participant != FUZZ_PARTICIPANT:
            state["frame"] = True

    def on_status(_channel, data):
        try:
            msg = nbmsg.process_status_t.decode(data)
        except Exception:  # noqa: BLE001
            return
        if msg.participant == "sim" and msg.state in (2, 3):
            state["sim_gone"] = True

    def pump(timeout_s: float) -> None:
        if lc.handle_timeout(max(0, int(timeout_s * 1000))) > 0:
            while lc.handle_timeout(0) > 0:
                pass

    if on_ready:
        on_ready()  # the messages are made: a run started now is covered from its start
    if wait_for_sim_s > 0:
        sub = lc.subscribe("PROCESS_STATUS", on_first)
        deadline = time.monotonic() + wait_for_sim_s
        while not state["frame"] and time.monotonic() < deadline:
            if stop and stop():
                return result
            pump(0.02)
        lc.unsubscribe(sub)
        result.started_with_run = state["frame"]
        if not state["frame"]:
            return result
        lc.subscribe("PROCESS_STATUS", on_status).set_queue_capacity(0)
    if per_frame > 0 and lockstep:
        _paced_by_lockstep(lc, nbmsg, batch, result, per_frame, lockstep, state, duration_s,
                           stop)
        return result
    if per_frame > 0:
        # LCM's default queue of 30 per subscription drops frames while we publish.
        lc.subscribe("SIM_TRUTH", on_truth).set_queue_capacity(0)
    period = 1.0 / rate_hz
    start = time.monotonic()
    next_at = start
    while result.sent < count and time.monotonic() - start < duration_s:
        if stop and stop():
            break
        if per_frame > 0 and result.sent >= per_frame * max(1, state["frames"]):
            # Lockstep pacing: the simulator waits for its participants, so a budget per
            # frame slows the run down instead of overflowing socket buffers (a lost
            # datagram is a lost frame: docs/reliability.md).
            pump(0.005)
            if state["sim_gone"]:
                break
            continue
        msg = batch[result.sent]
        lc.publish(msg.channel, msg.data)
        result.sent += 1
        result.by_kind[msg.kind] += 1
        result.by_channel[msg.channel] += 1
        next_at += period
        if result.sent % 10 == 0:
            # Reading the bus here keeps our own socket from filling, and notices the end.
            if wait_for_sim_s > 0 or per_frame > 0:
                pump(0)
                if state["sim_gone"]:
                    break
            delay = next_at - time.monotonic()
            if delay > 0:
                time.sleep(delay)
    result.sim_stopped_before_done = state["sim_gone"] and result.sent < count
    result.frames_seen = state["frames"]
    result.wall_s = time.monotonic() - start
    return result


def _paced_by_lockstep(lc, nbmsg, batch, result: FuzzResult, per_frame: int, name: str,
                       state: dict, duration_s: float, stop) -> None:
    """The lockstep pacer of fuzz(): per_frame messages during each simulator frame, then
    SYNC(frame) as participant `name`; READY until the first frame; ends when the simulator
    stops (or after duration_s)."""
    frames: List[Tuple[int, int]] = []  # (utime, frame) of the simulator's frames, in order

    def on_truth(_channel, data):
        try:
            msg = nbmsg.sim_truth_t.decode(data)
        except Exception:  # noqa: BLE001 - only the simulator's frames count
            return
        if plausible.truth_message_ok(msg) and msg.frame_number > state["last_frame"]:
            state["last_frame"] = msg.frame_number
            frames.append((msg.utime, msg.frame_number))

    def send(n: int) -> None:
        for _ in range(min(n, len(batch) - result.sent)):
            msg = batch[result.sent]
            lc.publish(msg.channel, msg.data)
            result.sent += 1
            result.by_kind[msg.kind] += 1
            result.by_channel[msg.channel] += 1

    lc.subscribe("SIM_TRUTH", on_truth).set_queue_capacity(0)
    start = last_ready = time.monotonic()
    send(per_frame)  # during the READY handshake
    while not state["sim_gone"] and time.monotonic() - start < duration_s:
        if stop and stop():
            break
        if not frames and state["frames"] == 0 and time.monotonic() - last_ready > 0.1:
            ready = nbmsg.process_status_t()
            ready.participant, ready.state, ready.detail = name, ready.STATE_READY, "fuzzer"
            lc.publish("PROCESS_STATUS", ready.encode())
            last_ready = time.monotonic()
        if lc.handle_timeout(5) > 0:
            while lc.handle_timeout(0) > 0:
                pass
        while frames:
            utime, frame = frames.pop(0)
            state["frames"] += 1
            send(per_frame)
            sync = nbmsg.sync_t()
            sync.utime, sync.frame_number, sync.participant = utime, frame, name
            lc.publish("SYNC", sync.encode())
    result.sim_stopped_before_done = state["sim_gone"] and result.sent < len(batch)
    result.frames_seen = state["frames"]
    result.wall_s = time.monotonic() - start


def cmd_fuzz(args) -> int:
    from navbench import bus

    if not bus.in_private_namespace():
        bus.reexec_isolated()
    channels = args.channels.split(",") if args.channels else list(CHANNEL_TYPES)
    kinds = args.kinds.split(",") if args.kinds else list(KINDS)
    result = fuzz(url=args.lcm_url or "", count=args.count, rate_hz=args.rate,
                  duration_s=args.duration_s, seed=args.seed, channels=channels, kinds=kinds,
                  wait_for_sim_s=args.wait_for_sim_s, per_frame=args.per_frame,
                  on_ready=lambda: print("ready", flush=True), lockstep=args.lockstep or "")
    out = json.dumps(result.to_json(), sort_keys=True)
    if args.json:
        with open(args.json, "w") as fh:
            fh.write(out + "\n")
    print(out)
    if args.wait_for_sim_s > 0 and not result.started_with_run:
        print("navbench fuzz: no navbench process seen on the bus; nothing sent",
              file=sys.stderr)
        return 1
    return 0


def add_arguments(p) -> None:
    p.add_argument("--count", type=int, default=10_000, help="messages to send (default 10000)")
    p.add_argument("--rate", type=float, default=5000.0, help="at most this many per second")
    p.add_argument("--duration-s", type=float, default=60.0, help="wall-clock limit")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--channels", help=f"comma-separated (default: {','.join(CHANNEL_TYPES)})")
    p.add_argument("--kinds", help=f"comma-separated (default: {','.join(KINDS)})")
    p.add_argument("--wait-for-sim-s", type=float, default=0.0,
                   help="wait this long for a navbench process to announce itself; "
                        "stop when the simulator stops")
    p.add_argument("--per-frame", type=int, default=0,
                   help="at most this many messages per simulator frame (0: no such limit)")
    p.add_argument("--lockstep", metavar="NAME",
                   help="with --per-frame: take part in the run's lockstep under NAME, so that "
                        "exactly --per-frame messages go out in every frame (the simulator "
                        "must list NAME among its participants)")
    p.add_argument("--lcm-url", help="LCM URL (default: LCM_DEFAULT_URL or LCM's default)")
    p.add_argument("--json", help="also write the counts to this file")
    # The fuzzer always runs on a private bus: there is deliberately no --host-bus.


def register(sub) -> None:
    p = sub.add_parser("fuzz", help="publish hostile messages on every channel of a private bus")
    add_arguments(p)
    p.set_defaults(func=cmd_fuzz)


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m navbench.fuzz", description=__doc__.split("\n")[0])
    add_arguments(parser)
    return cmd_fuzz(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
