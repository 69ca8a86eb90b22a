"""Task segmentation: one row per measured navigation task, from the coach's TASK_EVENT
stream, checked against the planner's telemetry.

A task starts at its EVENT_START and ends at its first FINISH, TIMEOUT, HALT_CUT or CANCEL.
Only finished tasks that no HALT touched are ``counted`` in the statistics; tasks cut by a
HALT (the coach's HALT_CUT, or a STATE_HALT cycle in the task's telemetry) are flagged and
counted apart, as the thesis does.
"""

from __future__ import annotations

from collections import Counter
from typing import Dict, Optional

import numpy as np
import pandas as pd

from navbench.analysis import messages


class NoTasksError(ValueError):
    """A log with no measured navigation task in it."""


if not hasattr(messages.nbmsg, "task_event_t"):
    raise messages.MissingTypesError(
        "the built message types lack task_event_t (an older build); rebuild with "
        f"./navbench build (types from {list(messages.nbmsg.__path__)})"
    )
_E = messages.nbmsg.task_event_t
_T = messages.nbmsg.nav_telemetry_t
ENDINGS = {
    _E.EVENT_FINISH: "finish",
    _E.EVENT_TIMEOUT: "timeout",
    _E.EVENT_HALT_CUT: "halt_cut",
    _E.EVENT_CANCEL: "cancel",
}
STATE_LETTERS = {
    _T.STATE_IDLE: "I",
    _T.STATE_START: "S",
    _T.STATE_PATH_EXECUTION: "P",
    _T.STATE_CHANGE_TARGET: "C",
    _T.STATE_FINISH: "F",
    _T.STATE_HALT: "H",
}

TASK_COLUMNS = [
    "run",
    "scenario",
    "strategy",
    "task_id",
    "team",
    "robot_id",
    "start_utime",
    "end_utime",
    "outcome",
    "halt_cut",
    "counted",
    "n_target_changes",
    "change_utimes",
    "targets_x",
    "targets_y",
    "robots_x",
    "robots_y",
    "start_x",
    "start_y",
    "target_x",
    "target_y",
    "states",
    "n_cycles",
    "telemetry_rows",
]


def collapse_states(states: np.ndarray) -> str:
    """The state sequence with repeats collapsed, one letter per state (e.g. "SPCPF")."""
    if len(states) == 0:
        return ""
    states = np.asarray(states)
    keep = np.ones(len(states), dtype=bool)
    keep[1:] = states[1:] != states[:-1]
    return "".join(STATE_LETTERS.get(int(s), "?") for s in states[keep])


def _telemetry_by_robot_task(telemetry: pd.DataFrame) -> Dict[tuple, np.ndarray]:
    """(task_id, team, robot_id) -> that robot's telemetry row positions for the task, in
    time order."""
    groups: Dict[tuple, np.ndarray] = {}
    if not len(telemetry):
        return groups
    order = np.argsort(telemetry["utime"].to_numpy(), kind="stable")
    keys = telemetry[["task_id", "team", "robot_id"]].to_numpy()[order]
    frame = pd.DataFrame(keys, columns=["task_id", "team", "robot_id"])
    for key, rows in frame.groupby(["task_id", "team", "robot_id"], sort=False).indices.items():
        groups[tuple(int(k) for k in key)] = order[rows]
    return groups


def _task_row(
    task_id: int,
    events: pd.DataFrame,
    tel_groups: Dict[tuple, np.ndarray],
    states_all: np.ndarray,
    strategy_all: np.ndarray,
    manifest: Dict,
    run: str,
) -> Optional[Dict]:
    """The TASK_COLUMNS row of one task from its events (None without a Start)."""
    events = events.sort_values("utime", kind="stable")
    starts = events[events["event"] == _E.EVENT_START]
    if starts.empty:
        return None
    start = starts.iloc[0]
    team, robot = int(start["team"]), int(start["robot_id"])
    tel_rows = tel_groups.get((int(task_id), team, robot), np.zeros(0, dtype=np.int64))
    after = events[events["utime"] >= start["utime"]]
    ends = after[after["event"].isin(list(ENDINGS))]
    end = ends.iloc[0] if len(ends) else None
    end_utime = int(end["utime"]) if end is not None else int(after["utime"].max())
    changes = after[(after["event"] == _E.EVENT_TARGET_CHANGE) & (after["utime"] <= end_utime)]
    outcome = ENDINGS[int(end["event"])] if end is not None else "open"
    states = states_all[tel_rows]
    halt = outcome == "halt_cut" or bool((states == _T.STATE_HALT).any())
    strategy = manifest.get("strategy")
    if not strategy:
        names = Counter(strategy_all[tel_rows])
        strategy = names.most_common(1)[0][0] if names else "unknown"
    targets_x = [float(start["target_x"])] + changes["target_x"].astype(float).tolist()
    targets_y = [float(start["target_y"])] + changes["target_y"].astype(float).tolist()
    return {
        "run": run,
        "scenario": manifest.get("scenario") or str(start["scenario"]) or "unknown",
        "strategy": strategy,
        "task_id": int(task_id),
        "team": team,
        "robot_id": robot,
        "start_utime": int(start["utime"]),
        "end_utime": end_utime,
        "outcome": outcome,
        "halt_cut": halt,
        "counted": outcome == "finish" and not halt,
        "n_target_changes": len(changes),
        "change_utimes": changes["utime"].astype(np.int64).tolist(),
        "targets_x": targets_x,
        "targets_y": targets_y,
        # robot position (truth) at the start and at each target change
        "robots_x": [float(start["robot_x"])] + changes["robot_x"].astype(float).tolist(),
        "robots_y": [float(start["robot_y"])] + changes["robot_y"].astype(float).tolist(),
        "start_x": float(start["robot_x"]),
        "start_y": float(start["robot_y"]),
        "target_x": targets_x[-1],
        "target_y": targets_y[-1],
        "states": collapse_states(states),
        "n_cycles": len(tel_rows),
        "telemetry_rows": tel_rows,
    }


def segment(
    task_events: pd.DataFrame,
    telemetry: pd.DataFrame,
    manifest: Optional[Dict] = None,
    run: str = "",
) -> pd.DataFrame:
    """One row per measured task (TASK_COLUMNS). `telemetry_rows` holds the task's telemetry
    row positions in time order. Raises NoTasksError when there is none."""
    manifest = manifest or {}
    measured = (
        task_events[(task_events["measured"].astype(bool)) & (task_events["task_id"] >= 0)]
        if len(task_events)
        else task_events
    )
    if len(measured) == 0 or not (measured["event"] == _E.EVENT_START).any():
        raise NoTasksError(
            f"{run or 'log'}: no measured navigation task (no TASK_EVENT "
            "EVENT_START with measured=true)"
        )
    tel_groups = _telemetry_by_robot_task(telemetry)
    states_all = telemetry["state"].to_numpy() if len(telemetry) else np.zeros(0)
    strategy_all = telemetry["strategy"].to_numpy() if len(telemetry) else np.zeros(0)
    rows = []
    for task_id, events in measured.groupby("task_id", sort=False):
        row = _task_row(task_id, events, tel_groups, states_all, strategy_all, manifest, run)
        if row is not None:
            rows.append(row)
    if not rows:
        raise NoTasksError(f"{run or 'log'}: no measured navigation task")
    return pd.DataFrame(rows, columns=TASK_COLUMNS)
