"""``navbench fuzz``: hostile traffic on a run's bus, at a bounded rate for a bounded count
(the messages and what makes them hostile: hostile.py; docs/reliability.md)."""

from __future__ import annotations

import time
from collections import Counter
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Optional, Sequence, Tuple

from navbench.analysis import plausible
from navbench.experiments import bus
from navbench.experiments.hostile import CHANNEL_TYPES, FUZZ_PARTICIPANT, KINDS, Generator, Message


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
        return {
            "sent": self.sent,
            "by_kind": dict(self.by_kind),
            "by_channel": dict(self.by_channel),
            "started_with_run": self.started_with_run,
            "sim_stopped_before_done": self.sim_stopped_before_done,
            "frames_seen": self.frames_seen,
            "wall_s": round(self.wall_s, 3),
        }


class _Listener:
    """The fuzzer's view of the run it floods: whether a navbench process has announced
    itself, whether the simulator has stopped, and the simulator's frames."""

    def __init__(self, lc, nbmsg, out: bus.Publisher):
        self.lc, self.nb, self.out = lc, nbmsg, out
        self.announced = False
        self.sim_gone = False
        self.frames = 0  # simulator frames seen (handled, with the lockstep pacer)
        self.last_frame = -1
        self.queued: List[Tuple[int, int]] = []  # (utime, frame) not yet handled

    def _sim_frame(self, data) -> Optional[Tuple[int, int]]:
        # Only the simulator's frames count, not our own hostile ones: those never pass
        # this check (each carries an impossible value), and a real frame number only grows.
        try:
            msg = self.nb.sim_truth_t.decode(data)
        except Exception:  # noqa: BLE001 - only the simulator's frames count
            return None
        if plausible.truth_message_ok(msg) and msg.frame_number > self.last_frame:
            self.last_frame = msg.frame_number
            return msg.utime, msg.frame_number
        return None

    def count_truth(self, _channel, data) -> None:
        if self._sim_frame(data) is not None:
            self.frames += 1

    def queue_truth(self, _channel, data) -> None:
        frame = self._sim_frame(data)
        if frame is not None:
            self.queued.append(frame)

    def _status(self, data):
        try:
            return self.nb.process_status_t.decode(data)
        except Exception:  # noqa: BLE001 - only a real, decodable status counts
            return None

    def on_first_status(self, _channel, data) -> None:
        msg = self._status(data)
        if msg is not None and msg.participant != FUZZ_PARTICIPANT:
            self.announced = True

    def on_status(self, _channel, data) -> None:
        msg = self._status(data)
        if msg is not None and msg.participant == "sim" and msg.state in (2, 3):
            self.sim_gone = True

    def pump(self, timeout_s: float) -> None:
        if self.lc.handle_timeout(max(0, int(timeout_s * 1000))) > 0:
            while self.lc.handle_timeout(0) > 0:
                pass


def _publish(out: bus.Publisher, msg: Message, result: FuzzResult) -> None:
    out.publish(msg.channel, msg.data)
    result.sent += 1
    result.by_kind[msg.kind] += 1
    result.by_channel[msg.channel] += 1


def _wait_for_run(
    listener: _Listener, wait_s: float, stop: Optional[Callable[[], bool]]
) -> Optional[bool]:
    """Waits for a navbench process's PROCESS_STATUS: True when one came, False when none
    did in `wait_s`, None when `stop` asked to end first."""
    sub = listener.lc.subscribe("PROCESS_STATUS", listener.on_first_status)
    deadline = time.monotonic() + wait_s
    while not listener.announced and time.monotonic() < deadline:
        if stop and stop():
            return None
        listener.pump(0.02)
    listener.lc.unsubscribe(sub)
    return listener.announced


def fuzz(
    url: str = "",
    count: int = 10_000,
    rate_hz: float = 5000.0,
    duration_s: float = 60.0,
    seed: int = 1,
    channels: Sequence[str] = tuple(CHANNEL_TYPES),
    kinds: Sequence[str] = KINDS,
    wait_for_sim_s: float = 0.0,
    per_frame: int = 0,
    stop: Optional[Callable[[], bool]] = None,
    on_ready: Optional[Callable[[], None]] = None,
    lockstep: str = "",
    uplink_url: str = "",
) -> FuzzResult:
    """Publishes up to `count` hostile messages at most `rate_hz`, for at most `duration_s`.

    wait_for_sim_s > 0: first waits (at most that long) for the first PROCESS_STATUS of a
    navbench process (participants announce READY every 100 ms before the first frame), and
    stops early when the simulator announces STOPPING/FAILED, so that the traffic lands
    inside a run: in its READY handshake and its frames. per_frame > 0: at most that many
    messages per simulator frame seen (and never more than rate_hz). lockstep NAME (with
    per_frame): take part in the run's lockstep under that name (the simulator must list
    it): exactly per_frame messages go out during each frame, before this fuzzer's SYNC, so
    the flood per frame does not depend on how fast the run or this process is. Must run on
    a private bus (navbench bus run -- ...). uplink_url: the uplink of a split bus (a
    run's: bus.uplink_url of its bus), where the channels the simulator reads go.
    """
    import lcm

    if count <= 0 or rate_hz <= 0 or duration_s <= 0:
        raise ValueError("count, rate and duration must be positive")
    gen = Generator(seed, channels, kinds)
    # Generated up front: making a message costs far more than publishing it, and a demo
    # run lasts only a few seconds of wall time.
    batch = [gen.next() for _ in range(count)]
    lc = lcm.LCM(url) if url else lcm.LCM()
    listener = _Listener(lc, gen.nbmsg, bus.Publisher(lc, uplink_url))
    result = FuzzResult()
    if on_ready:
        on_ready()  # the messages are made: a run started now is covered from its start
    if wait_for_sim_s > 0:
        started = _wait_for_run(listener, wait_for_sim_s, stop)
        if started is None:
            return result
        result.started_with_run = started
        if not started:
            return result
        lc.subscribe("PROCESS_STATUS", listener.on_status).set_queue_capacity(0)
    if per_frame > 0 and lockstep:
        _paced_by_lockstep(listener, batch, result, per_frame, lockstep, duration_s, stop)
    else:
        _paced_by_rate(
            listener, batch, result, rate_hz, duration_s, per_frame, wait_for_sim_s > 0, stop
        )
    return result


def _paced_by_rate(
    listener: _Listener,
    batch: List[Message],
    result: FuzzResult,
    rate_hz: float,
    duration_s: float,
    per_frame: int,
    watch_sim: bool,
    stop: Optional[Callable[[], bool]],
) -> None:
    """fuzz() without the lockstep: at most rate_hz, and (per_frame > 0) at most per_frame
    messages per simulator frame seen; ends when the simulator stops (watch_sim)."""
    lc = listener.lc
    if per_frame > 0:
        # LCM's default queue of 30 per subscription drops frames while we publish.
        lc.subscribe("SIM_TRUTH", listener.count_truth).set_queue_capacity(0)
    period = 1.0 / rate_hz
    start = time.monotonic()
    next_at = start
    while result.sent < len(batch) and time.monotonic() - start < duration_s:
        if stop and stop():
            break
        if per_frame > 0 and result.sent >= per_frame * max(1, listener.frames):
            # Lockstep pacing: the simulator waits for its participants, so a budget per
            # frame slows the run down instead of overflowing socket buffers (a lost
            # datagram is a lost frame: docs/reliability.md).
            listener.pump(0.005)
            if listener.sim_gone:
                break
            continue
        _publish(listener.out, batch[result.sent], result)
        next_at += period
        if result.sent % 10 == 0:
            # Reading the bus here keeps our own socket from filling, and notices the end.
            if watch_sim or per_frame > 0:
                listener.pump(0)
                if listener.sim_gone:
                    break
            delay = next_at - time.monotonic()
            if delay > 0:
                time.sleep(delay)
    result.sim_stopped_before_done = listener.sim_gone and result.sent < len(batch)
    result.frames_seen = listener.frames
    result.wall_s = time.monotonic() - start


def _paced_by_lockstep(
    listener: _Listener,
    batch: List[Message],
    result: FuzzResult,
    per_frame: int,
    name: str,
    duration_s: float,
    stop: Optional[Callable[[], bool]],
) -> None:
    """The lockstep pacer of fuzz(): per_frame messages during each simulator frame, then
    SYNC(frame) as participant `name`; READY until the first frame; ends when the simulator
    stops (or after duration_s)."""
    lc, nb = listener.lc, listener.nb

    def send(n: int) -> None:
        for _ in range(min(n, len(batch) - result.sent)):
            _publish(listener.out, batch[result.sent], result)

    lc.subscribe("SIM_TRUTH", listener.queue_truth).set_queue_capacity(0)
    start = last_ready = time.monotonic()
    send(per_frame)  # during the READY handshake
    while not listener.sim_gone and time.monotonic() - start < duration_s:
        if stop and stop():
            break
        if not listener.queued and listener.frames == 0 and time.monotonic() - last_ready > 0.1:
            ready = nb.process_status_t()
            ready.participant, ready.state, ready.detail = name, ready.STATE_READY, "fuzzer"
            listener.out.publish("PROCESS_STATUS", ready.encode())
            last_ready = time.monotonic()
        listener.pump(0.005)
        while listener.queued:
            utime, frame = listener.queued.pop(0)
            listener.frames += 1
            send(per_frame)
            sync = nb.sync_t()
            sync.utime, sync.frame_number, sync.participant = utime, frame, name
            listener.out.publish("SYNC", sync.encode())
    result.sim_stopped_before_done = listener.sim_gone and result.sent < len(batch)
    result.frames_seen = listener.frames
    result.wall_s = time.monotonic() - start
