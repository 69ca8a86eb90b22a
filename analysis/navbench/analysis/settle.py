"""Where a task's time goes: approach and settle, overshoot and re-entries, and the per-cycle
drift of the time estimate (docs/metrics.md, "Approach and settle" and "Precision").

- **approach**: from Start to the first SIM_TRUTH frame within the finish tolerance of the
  task's last target (counted from when that target was given);
- **settle**: from there to the task's end (Finish);
- **overshoot**: how far the robot went past the goal along its approach direction;
- **re-entries**: how often it came back into the tolerance after leaving it.

Pure functions over arrays; ``with_columns`` is the per-run driver the pipeline calls.
"""

from __future__ import annotations

from typing import Dict

import numpy as np
import pandas as pd

from navbench.analysis import messages

_T = messages.nbmsg.nav_telemetry_t
# navbench-planner's Finish rule (--finish-tolerance-m, --finish-speed-mps defaults): the
# robot within this of its target, slower than FINISH_SPEED_MPS.
FINISH_TOLERANCE_M = 0.03
FINISH_SPEED_MPS = 0.2

COLUMNS = ("approach_s", "settle_s", "overshoot_m", "reentries", "rmse_time_drift_s")
_NAN = float("nan")


def approach_settle(
    utime: np.ndarray,
    x_m: np.ndarray,
    y_m: np.ndarray,
    start_utime: int,
    end_utime: int,
    since_utime: int,
    goal: tuple,
    tolerance_m: float = FINISH_TOLERANCE_M,
) -> Dict[str, float]:
    """approach_s, settle_s, overshoot_m and reentries of one task from its robot's truth
    track (utime ascending, us). The last target `goal` was given at `since_utime`; the
    approach direction is from the robot's position then to the goal. Without a frame
    within `tolerance_m` of the goal, approach and settle are NaN (reentries too)."""
    window = (utime >= since_utime) & (utime <= end_utime)
    u, x, y = utime[window], x_m[window], y_m[window]
    out = {"approach_s": _NAN, "settle_s": _NAN, "overshoot_m": _NAN, "reentries": _NAN}
    if not len(u):
        return out
    gx, gy = goal
    away = np.array([gx - x[0], gy - y[0]])
    length = float(np.hypot(*away))
    if length > 0.0:
        # past the goal = beyond it along the approach direction; never negative
        beyond = (x - gx) * away[0] / length + (y - gy) * away[1] / length
        out["overshoot_m"] = float(max(0.0, beyond.max()))
    else:
        out["overshoot_m"] = 0.0
    inside = np.hypot(x - gx, y - gy) <= tolerance_m
    if not inside.any():
        return out
    first = int(np.argmax(inside))
    out["approach_s"] = (u[first] - start_utime) * 1e-6
    out["settle_s"] = (end_utime - u[first]) * 1e-6
    after = inside[first:]
    out["reentries"] = float(np.count_nonzero(after[1:] & ~after[:-1]))
    return out


def time_estimate_drift_s(
    utime: np.ndarray,
    estimate_s: np.ndarray,
    goal_x: np.ndarray,
    goal_y: np.ndarray,
    state: np.ndarray,
) -> np.ndarray:
    """Per-cycle drift of the remaining-time estimate, s: for consecutive cycles k-1, k
    (time order) with the same goal and k a Path Execution cycle,
    ``T_{k-1} - (u_k - u_{k-1}) - T_k``: how much the estimate moved beyond the time that
    passed. A plan that is kept, and kept to, drifts 0; this is the first difference of
    the logged ``time_error`` within a target."""
    if len(utime) < 2:
        return np.zeros(0)
    same = (goal_x[1:] == goal_x[:-1]) & (goal_y[1:] == goal_y[:-1])
    same &= state[1:] == _T.STATE_PATH_EXECUTION
    drift = estimate_s[:-1] - (utime[1:] - utime[:-1]) * 1e-6 - estimate_s[1:]
    return drift[same]


def _rmse(errors: np.ndarray) -> float:
    errors = errors[np.isfinite(errors)]
    return float(np.sqrt(np.mean(errors**2))) if len(errors) else _NAN


def _task_drift(rows: np.ndarray, telemetry: pd.DataFrame) -> float:
    if len(rows) < 2:
        return _NAN
    part = telemetry.iloc[rows]
    planning = np.isin(
        part["state"].to_numpy(),
        (_T.STATE_START, _T.STATE_PATH_EXECUTION, _T.STATE_CHANGE_TARGET),
    )
    part = part[planning]
    return _rmse(
        time_estimate_drift_s(
            part["utime"].to_numpy(),
            part["estimated_time_to_goal"].to_numpy(float),
            part["goal_x"].to_numpy(float),
            part["goal_y"].to_numpy(float),
            part["state"].to_numpy(),
        )
    )


def with_columns(
    tasks: pd.DataFrame,
    truth: pd.DataFrame,
    telemetry: pd.DataFrame,
    tolerance_m: float = FINISH_TOLERANCE_M,
) -> pd.DataFrame:
    """`tasks` (one run's, from tasks.segment) with COLUMNS added."""
    out = tasks.copy()
    tracks = {}
    if len(truth):
        ordered = truth.sort_values(["team", "id", "utime"], kind="stable")
        for key, index in ordered.groupby(["team", "id"], sort=False).indices.items():
            part = ordered.iloc[index]
            tracks[(int(key[0]), int(key[1]))] = (
                part["utime"].to_numpy(),
                part["x"].to_numpy(float),
                part["y"].to_numpy(float),
            )
    utime = telemetry["utime"].to_numpy() if len(telemetry) else np.zeros(0, np.int64)
    values: Dict[str, list] = {name: [] for name in COLUMNS}
    for _, task in tasks.iterrows():
        t0, t1 = int(task["start_utime"]), int(task["end_utime"])
        since = int(task["change_utimes"][-1]) if task["change_utimes"] else t0
        track = tracks.get((int(task["team"]), int(task["robot_id"])))
        if track is None or task["outcome"] != "finish":
            split = {name: _NAN for name in COLUMNS[:4]}
        else:
            goal = (float(task["target_x"]), float(task["target_y"]))
            split = approach_settle(*track, t0, t1, since, goal, tolerance_m)
        rows = np.asarray(task["telemetry_rows"], dtype=np.int64)
        rows = rows[(utime[rows] >= t0) & (utime[rows] <= t1)] if len(rows) else rows
        split["rmse_time_drift_s"] = _task_drift(rows, telemetry)
        for name in COLUMNS:
            values[name].append(split[name])
    for name in COLUMNS:
        out[name] = values[name]
    return out
