"""The state of a running bus for ``navbench view --live`` and ``navbench run --view``.

One thread listens to every channel of the bus it runs on (it publishes nothing, and is
no lockstep participant, so it can never slow a run down) and keeps only the newest of
each thing: the last SIM_TRUTH (decoded when a page asks for it), each robot's last
telemetry cycle, the referee's state. Fouls and task events are kept in full (a page that
joins late still gets them). A page gets the newest state each time it has drawn the last
one, so a slow browser sees fewer frames, never older ones (server.py).
"""

from __future__ import annotations

import math
import struct
import threading
import time
from typing import Dict, List, Optional

import numpy as np

from navbench.analysis import messages, wire
from navbench.viewer import events as run_events

_BALL = struct.Struct(">6d")
# The page's task list and timeline keep this many fouls and task events at most.
EVENTS_KEPT = 20000


def _r(value: float) -> Optional[float]:
    value = float(value)
    return round(value, 6) if math.isfinite(value) else None


def telemetry_of(msg) -> Dict:
    """One nav_telemetry_t as the page's telemetry dict (scene.telemetry_dict's keys)."""
    obstacles = [
        {
            "kind": int(o.kind),
            **{k: _r(getattr(o, k)) for k in ("x", "y", "max_x", "max_y", "vx", "vy", "radius")},
        }
        for o in getattr(msg, "obstacles", [])
    ]
    return {
        "utime": int(msg.utime),
        "team": int(msg.team),
        "robot_id": int(msg.robot_id),
        "task_id": int(msg.task_id),
        "state": run_events.NAV_STATE_NAMES.get(int(msg.state), str(msg.state)),
        "plan_status": run_events.PLAN_STATUS_NAMES.get(int(msg.plan_status), "?"),
        "strategy": msg.strategy,
        "goal": [_r(msg.goal_x), _r(msg.goal_y)],
        "states": {
            name: [_r(getattr(msg, f"{name}_{c}")) for c in ("x", "y", "vx", "vy")]
            for name in ("vision", "filtered", "predicted", "reference")
        },
        "distance_to_goal": _r(msg.distance_to_goal),
        "estimated_time_to_goal": _r(msg.estimated_time_to_goal),
        "elapsed_time": _r(msg.elapsed_time),
        "position_error": _r(msg.position_error),
        "planning_time_us": int(msg.planning_time_us),
        "plan": [[_r(s.t), _r(s.x), _r(s.y), _r(s.vx), _r(s.vy)] for s in msg.samples],
        "obstacles": obstacles,
    }


def truth_of(data: bytes) -> Dict:
    """A SIM_TRUTH's frame, robots and ball (the analysis's fast decoder)."""
    utime, frame, count, raw = wire.decode_truth(data)
    robots = np.frombuffer(raw, dtype=wire.ROBOT_DTYPE, count=count)
    x, y = _BALL.unpack_from(data, len(data) - _BALL.size)[:2]
    return {
        "utime": int(utime),
        "frame": int(frame),
        "robots": [
            [int(r["team"]), int(r["id"]), *(_r(r[k]) for k in ("x", "y", "theta", "vx", "vy"))]
            for r in robots
        ],
        "ball": [_r(x), _r(y)],
    }


class LiveState:
    """What a bus has said, newest first; thread-safe. `receive` is the LCM handler."""

    def __init__(self):
        self._lock = threading.Lock()
        self._changed = threading.Condition(self._lock)
        self._truth: Optional[bytes] = None
        self.version = 0  # SIM_TRUTH frames received
        self.received: Dict[str, int] = {}
        self.undecodable = 0
        self._telemetry: Dict[str, Dict] = {}
        self._referee: Optional[Dict] = None
        self.game_events: List[Dict] = []
        self.task_events: List[Dict] = []
        self.ended = False

    def receive(self, channel: str, data: bytes) -> None:
        with self._lock:
            self.received[channel] = self.received.get(channel, 0) + 1
            if channel == "SIM_TRUTH":
                self._truth = bytes(data)
                self.version += 1
                self._changed.notify_all()
                return
        if channel in ("NAV_TELEMETRY", "GAME_EVENT", "TASK_EVENT", "REFEREE"):
            self._decoded(channel, messages.decode(data))

    def _decoded(self, channel: str, msg) -> None:
        if msg is None:
            with self._lock:
                self.undecodable += 1
            return
        with self._lock:
            if channel == "NAV_TELEMETRY":
                # one robot's cycle, or (after issue 17) a batch of a team's robots
                for one in getattr(msg, "robots", None) or [msg]:
                    self._telemetry[f"{one.team}:{one.robot_id}"] = telemetry_of(one)
            elif channel == "REFEREE":
                state = run_events.GAME_STATE_NAMES.get(int(msg.game_state), "?")
                self._referee = {"utime": int(msg.state_since_utime), "state": state}
            elif channel == "GAME_EVENT" and len(self.game_events) < EVENTS_KEPT:
                self.game_events.append(run_events.game_event(msg))
            elif channel == "TASK_EVENT" and len(self.task_events) < EVENTS_KEPT:
                self.task_events.append(run_events.task_event(msg))

    def wait_newer(self, version: int, timeout_s: float) -> int:
        """Blocks until a frame newer than `version` arrived (or the timeout); the newest."""
        with self._lock:
            self._changed.wait_for(lambda: self.version > version or self.ended, timeout_s)
            return self.version

    def end(self) -> None:
        with self._lock:
            self.ended = True
            self._changed.notify_all()

    def snapshot(self, game_from: int = 0, task_from: int = 0) -> Optional[Dict]:
        """The newest state, with the fouls and task events from the given positions on;
        None before the first frame."""
        with self._lock:
            truth, version = self._truth, self.version
            telemetry = dict(self._telemetry)
            referee = self._referee
            game = self.game_events[game_from:]
            tasks = self.task_events[task_from:]
        if truth is None:
            return None
        state = truth_of(truth)
        stale = state["utime"] - 250_000
        state.update(
            version=version,
            referee=referee,
            telemetries={k: v for k, v in telemetry.items() if v["utime"] >= stale},
            new_game_events=game,
            new_task_events=tasks,
        )
        return state


class Listener:
    """The LCM thread feeding a LiveState; `url` None is the bus's default
    (LCM_DEFAULT_URL)."""

    def __init__(self, state: LiveState, url: Optional[str] = None):
        import lcm

        self.state = state
        self._lcm = lcm.LCM(url) if url else lcm.LCM()
        self._lcm.subscribe(".*", self.state.receive)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, name="viewer-lcm", daemon=True)

    def start(self) -> "Listener":
        self._thread.start()
        return self

    def _loop(self) -> None:
        bus = self._lcm
        while not self._stop.is_set():
            bus.handle_timeout(100)

    def stop(self) -> None:
        self._stop.set()
        self._thread.join(timeout=2.0)
        self._lcm = None  # lcm.LCM has no close: its socket goes with the last reference
        self.state.end()


def wait_first_frame(state: LiveState, timeout_s: float) -> bool:
    deadline = time.monotonic() + timeout_s
    while state.version == 0 and time.monotonic() < deadline:
        state.wait_newer(0, 0.1)
    return state.version > 0
