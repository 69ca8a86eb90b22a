"""The run's discrete happenings as JSON-ready lists: its tasks (the segmentation of
``navbench tables``), the coach's task events, the referee's fouls and game states."""

from __future__ import annotations

import math
import warnings
from pathlib import Path
from typing import Dict, List, Tuple

import numpy as np

from navbench.analysis import messages

_E = messages.nbmsg.task_event_t
_G = messages.nbmsg.game_event_t
_R = messages.nbmsg.referee_state_t
_T = messages.nbmsg.nav_telemetry_t


def _names(cls, prefix: str) -> Dict[int, str]:
    """Constant value -> its name without `prefix` (EVENT_START -> START)."""
    return {
        getattr(cls, name): name[len(prefix) :]
        for name in dir(cls)
        if name.startswith(prefix) and isinstance(getattr(cls, name), int)
    }


TASK_EVENT_NAMES = _names(_E, "EVENT_")
GAME_EVENT_NAMES = {
    value: name
    for value, name in _names(_G, "").items()
    if name.isupper() and not name.startswith("_")
}
GAME_STATE_NAMES = _names(_R, "GAME_")
NAV_STATE_NAMES = _names(_T, "STATE_")
PLAN_STATUS_NAMES = _names(_T, "PLAN_")
TEAM_NAMES = {0: "blue", 1: "yellow", -1: "none"}


def _finite(value) -> float | None:
    value = float(value)
    return value if math.isfinite(value) else None


def task_event(r) -> Dict:
    """A task_event_t (a message or a table row with its fields)."""
    return {
        "utime": int(r.utime),
        "task_id": int(r.task_id),
        "event": TASK_EVENT_NAMES.get(int(r.event), str(r.event)),
        "team": int(r.team),
        "robot_id": int(r.robot_id),
        "measured": bool(r.measured),
        "target_index": int(r.target_index),
        "robot": [_finite(r.robot_x), _finite(r.robot_y)],
        "target": [_finite(r.target_x), _finite(r.target_y)],
        "detail": str(r.detail),
    }


def game_event(r) -> Dict:
    """A game_event_t (a message or a table row with its fields)."""
    return {
        "utime": int(r.utime),
        "type": GAME_EVENT_NAMES.get(int(r.type), str(r.type)),
        "by_team": TEAM_NAMES.get(int(r.by_team), str(r.by_team)),
        "violator": [int(r.violator_team), int(r.violator_id)],
        "victim": [int(r.victim_team), int(r.victim_id)],
        "x": _finite(r.x),
        "y": _finite(r.y),
        "crash_speed": _finite(r.crash_speed),
        "invasion_depth": _finite(r.invasion_depth),
        "speed": _finite(r.speed),
    }


def task_events(table) -> List[Dict]:
    return [task_event(r) for r in table.itertuples(index=False)]


def game_events(table) -> List[Dict]:
    return [game_event(r) for r in table.itertuples(index=False)]


def referee_changes(table) -> List[Dict]:
    """One entry per change of the game state (the referee sends its state every frame)."""
    out: List[Dict] = []
    for r in table.itertuples(index=False):
        state = GAME_STATE_NAMES.get(int(r.game_state), str(r.game_state))
        if out and out[-1]["state"] == state:
            continue
        out.append({"utime": int(r.utime), "state": state})
    return out


def _task_dict(task, telemetry_utime: np.ndarray) -> Dict:
    rows = np.asarray(task["telemetry_rows"], dtype=np.int64)
    first_plan = int(telemetry_utime[rows[0]]) if len(rows) else None
    metric = {
        name: _finite(task[name]) if name in task else None
        for name in ("total_time_s", "avg_speed_mps", "dispersion")
    }
    return {
        "task_id": int(task["task_id"]),
        "team": int(task["team"]),
        "robot_id": int(task["robot_id"]),
        "start_utime": int(task["start_utime"]),
        "end_utime": int(task["end_utime"]),
        "first_plan_utime": first_plan,
        "outcome": str(task["outcome"]),
        "halt_cut": bool(task["halt_cut"]),
        "counted": bool(task["counted"]),
        "change_utimes": [int(u) for u in task["change_utimes"]],
        "targets": [[float(x), float(y)] for x, y in zip(task["targets_x"], task["targets_y"])],
        "states": str(task["states"]),
        "n_cycles": int(task["n_cycles"]),
        **metric,
    }


def tasks(frames, manifest: Dict, log: Path) -> Tuple[List[Dict], np.ndarray, List[str]]:
    """(the tasks as `navbench tables` segments them, their telemetry rows back to back
    with each task's [start, end) in its "rows", problems). A log without a measured task
    has none; the metrics are left out (None) if they cannot be computed."""
    from navbench.analysis import discover, metrics
    from navbench.analysis import tasks as segmentation

    name = discover.Run(Path(log), manifest).name
    try:
        table = segmentation.segment(frames.task_events, frames.telemetry, manifest, name)
    except segmentation.NoTasksError as error:
        return [], np.zeros(0, dtype=np.int64), [str(error)]
    problems: List[str] = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            table = metrics.task_metrics(
                table, frames.telemetry, frames.samples, frames.truth, frames.game_events
            )
        except (ValueError, KeyError, IndexError) as error:
            problems.append(f"{log}: the task metrics could not be computed ({error})")
    problems += [str(w.message) for w in caught]
    utime = frames.telemetry["utime"].to_numpy(np.int64)
    out, rows, offset = [], [], 0
    for _, task in table.iterrows():
        entry = _task_dict(task, utime)
        task_rows = np.asarray(task["telemetry_rows"], dtype=np.int64)
        entry["rows"] = [offset, offset + len(task_rows)]
        offset += len(task_rows)
        rows.append(task_rows)
        out.append(entry)
    return out, (np.concatenate(rows) if rows else np.zeros(0, dtype=np.int64)), problems
