"""Metrics: pure functions over arrays and DataFrames (docs/metrics.md has every formula).

Nothing here reads a file or starts a process (the physical lower bound, which asks
navbench-traj, is lower_bound.py).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, List

import numpy as np
import pandas as pd

from navbench.analysis import dispersion as dispersion_mod
from navbench.analysis import messages

_G = messages.nbmsg.game_event_t
_T = messages.nbmsg.nav_telemetry_t
CRASHES = (_G.BOT_CRASH_UNIQUE, _G.BOT_CRASH_DRAWN)


# ---- time and speed ------------------------------------------------------------------


def total_time_s(start_utime: int, end_utime: int) -> float:
    """Task duration from its Start to its end event, s."""
    return (end_utime - start_utime) * 1e-6


def distance_travelled_m(x_m: np.ndarray, y_m: np.ndarray) -> float:
    """Length of the polyline through the truth positions, m."""
    if len(x_m) < 2:
        return 0.0
    return float(np.hypot(np.diff(x_m), np.diff(y_m)).sum())


def average_speed_mps(distance_m: float, time_s: float) -> float:
    return distance_m / time_s if time_s > 0 else float("nan")


# ---- precision -----------------------------------------------------------------------


def rmse(errors: np.ndarray) -> float:
    errors = np.asarray(errors, dtype=float)
    errors = errors[np.isfinite(errors)]
    return float(np.sqrt(np.mean(errors**2))) if len(errors) else float("nan")


def plan_positions_at(
    samples: np.ndarray, starts: np.ndarray, counts: np.ndarray, dt_s: np.ndarray
) -> np.ndarray:
    """Position of trajectory k at time dt_s[k] after its own start (linear between samples,
    held at the ends), for many trajectories at once. samples columns are t, x, y, vx, vy."""
    out = np.full((len(starts), 2), np.nan)
    ok = counts > 0
    if not ok.any():
        return out
    starts, counts, dt_s = starts[ok], counts[ok], dt_s[ok]
    rows = np.concatenate([np.arange(s, s + c) for s, c in zip(starts, counts)])
    owner = np.repeat(np.arange(len(starts)), counts)
    t = samples[rows, 0]
    # put every trajectory on its own stretch of one global time axis
    span = float(np.nanmax(t) - np.nanmin(t)) + 1.0 if len(t) else 1.0
    shift = owner * span * 2.0
    axis = t + shift
    first_t = t[np.cumsum(counts) - counts]
    last_t = t[np.cumsum(counts) - 1]
    query = np.clip(dt_s, first_t, last_t) + np.arange(len(starts)) * span * 2.0
    x = np.interp(query, axis, samples[rows, 1])
    y = np.interp(query, axis, samples[rows, 2])
    out[np.flatnonzero(ok)] = np.column_stack([x, y])
    return out


def position_errors_m(
    cycle_utime: np.ndarray,
    sample_start: np.ndarray,
    num_samples: np.ndarray,
    samples: np.ndarray,
    actual_x_m: np.ndarray,
    actual_y_m: np.ndarray,
) -> np.ndarray:
    """|actual position at cycle k - trajectory of cycle k-1 evaluated at cycle k's time|, m,
    for k = 1..n-1 (cycles in time order)."""
    if len(cycle_utime) < 2:
        return np.zeros(0)
    dt_s = (cycle_utime[1:] - cycle_utime[:-1]) * 1e-6
    planned = plan_positions_at(samples, sample_start[:-1], num_samples[:-1], dt_s)
    return np.hypot(actual_x_m[1:] - planned[:, 0], actual_y_m[1:] - planned[:, 1])


def time_estimate_errors_s(
    cycle_utime: np.ndarray, estimate_s: np.ndarray, arrival_utime: int
) -> np.ndarray:
    """Estimated remaining time - actual remaining time to `arrival_utime`, s, per cycle."""
    return np.asarray(estimate_s, dtype=float) - (arrival_utime - cycle_utime) * 1e-6


# ---- safety --------------------------------------------------------------------------


def attribute_game_events(game_events: pd.DataFrame, tasks: pd.DataFrame) -> pd.DataFrame:
    """Game events with the task (row label of `tasks`) each belongs to, or -1.

    An event belongs to the task running on its violator robot at its time; a crash whose
    violator runs no task belongs to the victim's task. Each event counts once."""
    events = game_events.copy()
    events["task"] = -1
    if events.empty or tasks.empty:
        return events
    utime = events["utime"].to_numpy()
    assigned = np.full(len(events), -1)
    for role in ("violator", "victim"):
        team = events[f"{role}_team"].to_numpy()
        rid = events[f"{role}_id"].to_numpy()
        for label, task in tasks.iterrows():
            hit = (
                (assigned == -1)
                & (team == task["team"])
                & (rid == task["robot_id"])
                & (utime >= task["start_utime"])
                & (utime <= task["end_utime"])
            )
            if role == "victim":
                hit &= np.isin(events["type"].to_numpy(), CRASHES)
            assigned[hit] = label
    events["task"] = assigned
    return events


def safety_summary(events: pd.DataFrame) -> Dict[str, float]:
    """Collisions (count, mean crash speed m/s) and invasions (count, mean depth m)."""
    crashes = events[events["type"].isin(CRASHES)]
    invasions = events[events["type"] == _G.DEFENSE_AREA_INVASION]
    return {
        "collisions": int(len(crashes)),
        "mean_crash_speed_mps": float(crashes["crash_speed"].mean())
        if len(crashes)
        else float("nan"),
        "invasions": int(len(invasions)),
        "mean_invasion_depth_m": float(invasions["invasion_depth"].mean())
        if len(invasions)
        else float("nan"),
    }


# ---- Table 1 (navigation state machine) ------------------------------------------------


def table1_quantities(task: pd.Series) -> Dict[str, List[float]]:
    """The thesis's Table 1 quantities of one task (lists: some occur once per Change
    Target). Positions are the robot's truth positions the coach stamped on its events."""
    start_s = task["start_utime"] * 1e-6
    end_s = task["end_utime"] * 1e-6
    changes_s = [u * 1e-6 for u in task["change_utimes"]]
    tx, ty = task["targets_x"], task["targets_y"]
    rx, ry = task["robots_x"], task["robots_y"]
    out: Dict[str, List[float]] = {
        "total_time_s": [end_s - start_s],
        "change_to_finish_s": [end_s - changes_s[-1]] if changes_s else [],
        "completion_at_change": [],
        "distance_at_start_m": [float(np.hypot(tx[0] - rx[0], ty[0] - ry[0]))],
        "distance_leaving_change_m": [],
        "time_to_first_change_s": [changes_s[0] - start_s] if changes_s else [],
        "time_between_changes_s": list(np.diff(changes_s)) if len(changes_s) > 1 else [],
        "number_of_changes": [float(len(changes_s))],
    }
    for k in range(1, len(tx)):
        # target k-1 was in force from event k-1 (robot at r[k-1]) to event k (robot at r[k])
        before = np.hypot(tx[k - 1] - rx[k - 1], ty[k - 1] - ry[k - 1])
        at = np.hypot(tx[k - 1] - rx[k], ty[k - 1] - ry[k])
        if before > 0:
            out["completion_at_change"].append(float(1.0 - at / before))
        out["distance_leaving_change_m"].append(float(np.hypot(tx[k] - rx[k], ty[k] - ry[k])))
    return out


# ---- per-run driver --------------------------------------------------------------------


def _track(truth: pd.DataFrame) -> Dict[tuple, Dict[str, np.ndarray]]:
    tracks = {}
    if truth.empty:
        return tracks
    ordered = truth.sort_values(["team", "id", "utime"], kind="stable")
    for key, rows in ordered.groupby(["team", "id"], sort=False).indices.items():
        part = ordered.iloc[rows]
        tracks[(int(key[0]), int(key[1]))] = {
            c: part[c].to_numpy() for c in ("utime", "x", "y", "vx", "vy")
        }
    return tracks


@dataclass(frozen=True)
class _Cycles:
    """The telemetry columns the per-task metrics use, as arrays (row = telemetry row)."""

    utime: np.ndarray
    state: np.ndarray
    estimate_s: np.ndarray
    sample_start: np.ndarray
    num_samples: np.ndarray

    @staticmethod
    def of(telemetry: pd.DataFrame) -> "_Cycles":
        if not len(telemetry):
            return _Cycles(
                np.zeros(0, np.int64), np.zeros(0), np.zeros(0), np.zeros(0, int), np.zeros(0, int)
            )
        return _Cycles(
            telemetry["utime"].to_numpy(),
            telemetry["state"].to_numpy(),
            telemetry["estimated_time_to_goal"].to_numpy(),
            telemetry["sample_start"].to_numpy(),
            telemetry["num_samples"].to_numpy(),
        )


def _travel(track, task: pd.Series):
    """(distance travelled m, truth velocity and position at the start) of the task's robot
    between its start and end; NaN and the coach's start position without a track."""
    t0, t1 = task["start_utime"], task["end_utime"]
    if track is None or not len(track["utime"]):
        return float("nan"), (0.0, 0.0), (task["start_x"], task["start_y"])
    lo, hi = np.searchsorted(track["utime"], [t0, t1], side="left")
    hi = min(hi + 1, len(track["utime"]))
    if hi > lo and track["utime"][hi - 1] > t1:
        hi -= 1
    distance = distance_travelled_m(track["x"][lo:hi], track["y"][lo:hi])
    i0 = min(lo, len(track["utime"]) - 1)
    return distance, (track["vx"][i0], track["vy"][i0]), (track["x"][i0], track["y"][i0])


def _task_dispersion(
    rows: np.ndarray, cycles: _Cycles, samples: np.ndarray, distance: float
) -> float:
    """Algorithm 1 over the task's Path Execution cycles (NaN without travel or paths)."""
    path_rows = rows[cycles.state[rows] == _T.STATE_PATH_EXECUTION] if len(rows) else rows
    if not len(path_rows) or distance != distance:
        return float("nan")
    picks = [
        np.arange(cycles.sample_start[r], cycles.sample_start[r] + cycles.num_samples[r])
        for r in path_rows
    ]
    sizes = np.array([len(p) for p in picks])
    if not sizes.sum():
        return float("nan")
    keep = sizes > 0
    xy = samples[np.concatenate(picks), 1:3]
    path_starts = (np.cumsum(sizes) - sizes)[keep]
    return dispersion_mod.dispersion(xy, path_starts, distance)


def _task_position_rmse(rows: np.ndarray, cycles: _Cycles, samples: np.ndarray, track) -> float:
    traj_rows = rows[cycles.num_samples[rows] > 0] if len(rows) else rows
    if len(traj_rows) < 2 or track is None or len(track["utime"]) < 2:
        return float("nan")
    u = cycles.utime[traj_rows]
    ax = np.interp(u, track["utime"], track["x"])
    ay = np.interp(u, track["utime"], track["y"])
    return rmse(
        position_errors_m(
            u, cycles.sample_start[traj_rows], cycles.num_samples[traj_rows], samples, ax, ay
        )
    )


def _task_time_rmse(rows: np.ndarray, cycles: _Cycles, task: pd.Series) -> float:
    if task["outcome"] != "finish" or not len(rows):
        return float("nan")
    since = task["change_utimes"][-1] if task["change_utimes"] else task["start_utime"]
    last = rows[cycles.utime[rows] >= since]
    # the estimate only predicts an arrival that happened: the last target's cycles
    last = last[
        np.isin(
            cycles.state[last], (_T.STATE_PATH_EXECUTION, _T.STATE_START, _T.STATE_CHANGE_TARGET)
        )
    ]
    return rmse(
        time_estimate_errors_s(cycles.utime[last], cycles.estimate_s[last], task["end_utime"])
    )


def _task_safety(events: pd.DataFrame) -> Dict:
    """safety_summary of one task's game events, and the crash speeds and invasion depths."""
    safety = safety_summary(events)
    safety["crash_speeds"] = events.loc[events["type"].isin(CRASHES), "crash_speed"].tolist()
    safety["invasion_depths"] = events.loc[
        events["type"] == _G.DEFENSE_AREA_INVASION, "invasion_depth"
    ].tolist()
    return safety


def _one_task(
    task: pd.Series, track, cycles: _Cycles, samples: np.ndarray, events: pd.DataFrame
) -> Dict:
    t0, t1 = task["start_utime"], task["end_utime"]
    duration = total_time_s(t0, t1)
    distance, start_v, start_p = _travel(track, task)
    rows = task["telemetry_rows"]
    rows = rows[(cycles.utime[rows] >= t0) & (cycles.utime[rows] <= t1)] if len(rows) else rows
    return {
        "total_time_s": duration,
        "distance_m": distance,
        "avg_speed_mps": average_speed_mps(distance, duration),
        "dispersion": _task_dispersion(rows, cycles, samples, distance),
        "rmse_position_m": _task_position_rmse(rows, cycles, samples, track),
        "rmse_time_s": _task_time_rmse(rows, cycles, task),
        "start_vx": float(start_v[0]),
        "start_vy": float(start_v[1]),
        "truth_start_x": float(start_p[0]),
        "truth_start_y": float(start_p[1]),
        **_task_safety(events),
    }


METRIC_COLUMNS = (
    "total_time_s",
    "distance_m",
    "avg_speed_mps",
    "dispersion",
    "rmse_position_m",
    "rmse_time_s",
    "collisions",
    "mean_crash_speed_mps",
    "invasions",
    "mean_invasion_depth_m",
    "crash_speeds",
    "invasion_depths",
    "start_vx",
    "start_vy",
    "truth_start_x",
    "truth_start_y",
)


def task_metrics(
    tasks: pd.DataFrame,
    telemetry: pd.DataFrame,
    samples: np.ndarray,
    truth: pd.DataFrame,
    game_events: pd.DataFrame,
) -> pd.DataFrame:
    """Adds the metric columns (METRIC_COLUMNS) to `tasks` (one run's tasks); returns a new
    DataFrame."""
    out = tasks.copy()
    tracks = _track(truth)
    cycles = _Cycles.of(telemetry)
    events = attribute_game_events(game_events, tasks)
    cols: Dict[str, list] = {name: [] for name in METRIC_COLUMNS}
    for label, task in tasks.iterrows():
        values = _one_task(
            task,
            tracks.get((task["team"], task["robot_id"])),
            cycles,
            samples,
            events[events["task"] == label],
        )
        for name in METRIC_COLUMNS:
            cols[name].append(values[name])
    for name, values in cols.items():
        out[name] = values
    return out


def planning_summary(planning_us: np.ndarray) -> Dict[str, float]:
    """Planning time statistics, ms."""
    ms = np.asarray(planning_us, dtype=float) * 1e-3
    if len(ms) == 0:
        return {
            "cycles": 0,
            **{k: float("nan") for k in ("mean_ms", "std_ms", "median_ms", "p95_ms", "max_ms")},
        }
    return {
        "cycles": int(len(ms)),
        "mean_ms": float(ms.mean()),
        "std_ms": float(ms.std(ddof=1)) if len(ms) > 1 else float("nan"),
        "median_ms": float(np.median(ms)),
        "p95_ms": float(np.percentile(ms, 95)),
        "max_ms": float(ms.max()),
    }
