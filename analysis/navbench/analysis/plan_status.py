"""Plan status counts: what each planning cycle came to (nav_telemetry_t.plan_status).

Per strategy over every telemetry cycle (the ``plan_status`` table), and per task over the
task's cycles (columns of tasks.csv). Logs from before the field carry -1 for every cycle
(wire.PLAN_STATUS_UNRECORDED): they are counted as ``unrecorded``, never as ``ok``.
"""

from __future__ import annotations

from typing import Dict, Sequence

import numpy as np
import pandas as pd

from navbench.analysis import messages

_T = messages.nbmsg.nav_telemetry_t
# nav_telemetry_t.PLAN_* -> name, in the enum's order; -1 for cycles of an older log
STATUSES = {
    _T.PLAN_OK: "ok",
    _T.PLAN_NO_PATH: "no_path",
    _T.PLAN_START_BLOCKED: "start_blocked",
    _T.PLAN_GOAL_MOVED: "goal_moved",
    _T.PLAN_TIMED_OUT: "timed_out",
    -1: "unrecorded",
}
NAMES = tuple(STATUSES.values())
# the per-task columns in tasks.csv
TASK_COLUMNS = tuple(f"plan_{name}" for name in NAMES)


def counts(statuses: Sequence[int]) -> Dict[str, int]:
    """Cycles per status name (every name, zeros included)."""
    values = np.asarray(statuses)
    return {name: int((values == code).sum()) for code, name in STATUSES.items()}


def with_task_counts(tasks: pd.DataFrame, telemetry: pd.DataFrame) -> pd.DataFrame:
    """`tasks` (one run's, from tasks.segment) with one column per status: the task's
    cycles (its ``telemetry_rows``, the same cycles as ``n_cycles``) with that status."""
    out = tasks.copy()
    column = telemetry["plan_status"].to_numpy() if len(telemetry) else np.zeros(0, np.int8)
    per_task = [
        counts(column[np.asarray(rows, dtype=np.int64)]) for rows in tasks["telemetry_rows"]
    ]
    for name, task_column in zip(NAMES, TASK_COLUMNS):
        out[task_column] = [c[name] for c in per_task]
    return out


def table(plan_status: Dict[str, np.ndarray], order: Sequence[str]) -> pd.DataFrame:
    """Cycles per status per strategy (`order`: the strategies, as the tables show them)."""
    rows = [
        {"strategy": name, "cycles": int(len(plan_status[name])), **counts(plan_status[name])}
        for name in order
    ]
    return pd.DataFrame(rows, columns=["strategy", "cycles", *NAMES])
