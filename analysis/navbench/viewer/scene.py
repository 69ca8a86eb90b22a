"""What the page asks of a recorded run, as JSON-ready dicts: the run (``run_info``), the
state at an instant (``state_at``) and a task's dispersion grid (``dispersion_grid``).

The state at t is the last SIM_TRUTH frame at or before t, exactly as recorded (never
interpolated: a drawn robot is where the simulator said it was), with the selected
robot's last telemetry cycle at or before t: its plan, goal, states and obstacles.
"""

from __future__ import annotations

import base64
import math
from typing import Dict, List, Optional

import numpy as np

from navbench.viewer import events as run_events
from navbench.viewer.index import OBSTACLE_COLUMNS, RunIndex

# Referee events stay on the field this long after they happen, s.
EVENT_SHOWN_S = 3.0
# A telemetry cycle older than this is not "this cycle" (the robot has no task now), s.
TELEMETRY_STALE_S = 0.25
# Trail points per robot at most (older points are thinned, never the newest).
TRAIL_POINTS = 240
# Dispersion overlay cell, m: Algorithm 1's 1 mm cells are far below a screen pixel, so
# the overlay shows the largest value in each DISPLAY_CELL_M square.
DISPLAY_CELL_M = 0.01
# The plan and telemetry states drawn for the selected robot, in this order.
STATE_FIELDS = ("vision", "filtered", "predicted", "reference")


def _r(value: float, digits: int = 6) -> Optional[float]:
    value = float(value)
    return round(value, digits) if math.isfinite(value) else None


def _rounded(values: np.ndarray, digits: int = 6) -> List:
    """`values` as nested lists, rounded, None where not finite (JSON has no NaN)."""
    out = np.round(np.asarray(values, dtype=np.float64), digits).astype(object)
    out[~np.isfinite(np.asarray(values, dtype=np.float64))] = None
    return out.tolist()


def run_info(index: RunIndex, view_command: str = "") -> Dict:
    """The run as the page first needs it: field, span, tasks, events, problems."""
    meta = index.meta
    return {
        "mode": "log",
        "log": meta["log"],
        "run": meta["run"],
        "division": meta["division"],
        "field": meta["field"],
        "robot_radius_m": meta["robot_radius_m"],
        "first_utime": meta["first_utime"],
        "last_utime": meta["last_utime"],
        "frames": index.frames,
        "tasks": [{k: v for k, v in t.items() if k != "rows"} for t in meta["tasks"]],
        "task_events": meta["task_events"],
        "game_events": meta["game_events"],
        "referee": meta["referee"],
        "problems": meta["problems"],
        "obstacles_recorded": meta["obstacles_recorded"],
        "view_command": view_command,
    }


def robots_of(index: RunIndex, frame: int) -> List[List]:
    rows = index.robot_rows(frame)
    team, rid = index["robot_team"][rows], index["robot_id"][rows]
    pose = index["robot_pose"][rows]
    return [[int(t), int(i), *(_r(v) for v in p)] for t, i, p in zip(team, rid, pose)]


def _obstacles(index: RunIndex, row: int) -> List[Dict]:
    start = index["obstacle_start"]
    if row + 1 >= len(start):
        return []
    block = index["obstacles"][int(start[row]) : int(start[row + 1])]
    return [
        {name: (int(v) if name == "kind" else _r(v)) for name, v in zip(OBSTACLE_COLUMNS, o)}
        for o in block
    ]


def telemetry_dict(index: RunIndex, row: int) -> Dict:
    """One telemetry cycle: its state, goal, the four states, the plan and obstacles."""
    columns = index.meta["telemetry_columns"]
    values = dict(zip(columns, index["tel_values"][row]))
    start, count = int(values["sample_start"]), int(values["num_samples"])
    plan = index["samples"][start : start + count]
    strategies = index.meta["strategies"]
    code = int(index["tel_strategy"][row])
    return {
        "row": int(row),
        "utime": int(values["utime"]),
        "team": int(values["team"]),
        "robot_id": int(values["robot_id"]),
        "task_id": int(values["task_id"]),
        "state": run_events.NAV_STATE_NAMES.get(int(values["state"]), str(values["state"])),
        "plan_status": run_events.PLAN_STATUS_NAMES.get(int(values["plan_status"]), "unrecorded"),
        "strategy": strategies[code] if 0 <= code < len(strategies) else "",
        "goal": [_r(values["goal_x"]), _r(values["goal_y"])],
        "states": {
            name: [_r(values[f"{name}_{c}"]) for c in ("x", "y", "vx", "vy")]
            for name in STATE_FIELDS
        },
        "distance_to_goal": _r(values["distance_to_goal"]),
        "estimated_time_to_goal": _r(values["estimated_time_to_goal"]),
        "elapsed_time": _r(values["elapsed_time"]),
        "position_error": _r(values["position_error"]),
        "planning_time_us": int(values["planning_time_us"]),
        "plan": _rounded(plan),
        "obstacles": _obstacles(index, row),
    }


def _trails(index: RunIndex, frame: int, seconds: float) -> Dict[str, List[List[float]]]:
    """Each robot's truth positions over the last `seconds`, at most TRAIL_POINTS each."""
    if seconds <= 0:
        return {}
    utime = index["frame_utime"]
    first = int(np.searchsorted(utime, utime[frame] - seconds * 1e6, side="left"))
    step = max(1, math.ceil((frame - first + 1) / TRAIL_POINTS))
    # counted back from the current frame, so the newest point is always there
    picks = np.arange(frame, first - 1, -step)[::-1]
    starts = index["frame_start"][picks]
    counts = index["frame_start"][picks + 1] - starts
    rows = np.concatenate([np.arange(s, s + c) for s, c in zip(starts, counts)])
    team, rid = index["robot_team"][rows], index["robot_id"][rows]
    xy = index["robot_pose"][rows, :2]
    out: Dict[str, List[List[float]]] = {}
    for key in np.unique(team.astype(np.int64) * 1000 + rid):
        mine = (team.astype(np.int64) * 1000 + rid) == key
        out[f"{key // 1000}:{key % 1000}"] = np.round(xy[mine], 5).tolist()
    return out


def _referee_at(index: RunIndex, utime: int) -> Optional[Dict]:
    state = None
    for change in index.meta["referee"]:
        if change["utime"] > utime:
            break
        state = change
    return state


def _task_at(index: RunIndex, team: int, robot_id: int, utime: int) -> Optional[int]:
    for task in index.meta["tasks"]:
        if (task["team"], task["robot_id"]) == (team, robot_id) and (
            task["start_utime"] <= utime <= task["end_utime"]
        ):
            return task["task_id"]
    return None


def state_at(
    index: RunIndex, utime: int, robot: Optional[tuple] = None, trail_s: float = 0.0
) -> Dict:
    """Everything drawn at `utime`: the frame, robots, ball, referee state, recent fouls,
    trails and, for the selected `robot` (team, id), its telemetry cycle and task."""
    frame = index.frame_at(int(utime))
    frame_utime = int(index["frame_utime"][frame])
    ball = index["ball_xy"][frame]
    shown_from = frame_utime - EVENT_SHOWN_S * 1e6
    out = {
        "utime": frame_utime,
        "frame": int(index["frame_number"][frame]),
        "index": frame,
        "prev_utime": int(index["frame_utime"][max(frame - 1, 0)]),
        "next_utime": int(index["frame_utime"][min(frame + 1, index.frames - 1)]),
        "robots": robots_of(index, frame),
        "ball": [_r(ball[0]), _r(ball[1])] if np.isfinite(ball).all() else None,
        "referee": _referee_at(index, frame_utime),
        "events": [e for e in index.meta["game_events"] if shown_from <= e["utime"] <= frame_utime],
        "trails": _trails(index, frame, trail_s),
        "telemetry": None,
        "task_id": None,
    }
    if robot is not None:
        team, rid = robot
        row = index.telemetry_at(team, rid, frame_utime)
        if row is not None and frame_utime - index.telemetry_value(row, "utime") <= (
            TELEMETRY_STALE_S * 1e6
        ):
            out["telemetry"] = telemetry_dict(index, row)
        out["task_id"] = _task_at(index, team, rid, frame_utime)
    return out


def find_task(index: RunIndex, task_id: int) -> Dict:
    for task in index.meta["tasks"]:
        if task["task_id"] == task_id:
            return task
    raise KeyError(f"no task {task_id} in this run")


def dispersion_grid(index: RunIndex, task_id: int, cell_m: float = DISPLAY_CELL_M) -> Dict:
    """The final Algorithm 1 grid of a task (its Path Execution plans), binned to `cell_m`
    squares holding the largest cell value in each; values as base64 bytes (0-255 for
    alpha 0-1), row-major from the bottom-left corner."""
    from navbench.analysis import dispersion as dispersion_mod
    from navbench.analysis import messages

    task = find_task(index, task_id)
    lo, hi = task["rows"]
    rows = np.asarray(index["task_rows"][lo:hi], dtype=np.int64)
    columns = index.meta["telemetry_columns"]
    values = index["tel_values"]
    state = values[rows, columns.index("state")].astype(int) if len(rows) else rows
    rows = rows[state == messages.nbmsg.nav_telemetry_t.STATE_PATH_EXECUTION]
    starts = values[rows, columns.index("sample_start")].astype(np.int64)
    counts = values[rows, columns.index("num_samples")].astype(np.int64)
    keep = counts > 0
    empty = {"task_id": task_id, "cells": 0, "score": task.get("dispersion")}
    if not keep.any():
        return {**empty, "width": 0, "height": 0}
    picks = np.concatenate([np.arange(s, s + c) for s, c in zip(starts[keep], counts[keep])])
    offsets = np.cumsum(counts[keep]) - counts[keep]
    grid = dispersion_mod.raster(index["samples"][picks, 1:3], offsets)
    per = max(1, int(round(cell_m / (dispersion_mod.CELL_MM / 1000.0))))
    bx, by = np.floor_divide(grid.ix, per), np.floor_divide(grid.iy, per)
    x0, y0 = int(bx.min()), int(by.min())
    width, height = int(bx.max()) - x0 + 1, int(by.max()) - y0 + 1
    image = np.zeros(width * height)
    np.maximum.at(image, (by - y0) * width + (bx - x0), grid.alpha)
    cell = per * dispersion_mod.CELL_MM / 1000.0
    return {
        **empty,
        "cells": int(len(grid.alpha)),
        "cell_m": cell,
        "x0": x0 * cell,
        "y0": y0 * cell,
        "width": width,
        "height": height,
        "vmax": 1.0,
        "values": base64.b64encode(np.round(image * 255).astype(np.uint8).tobytes()).decode(),
    }
