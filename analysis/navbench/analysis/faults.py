"""Planner faults: cycles of a run's own planner whose message breaks a physical bound (a
plan sample off the field, a planned speed no robot has).

They are the planner's defects, not hostile input (plausible.py): read_frames keeps them,
flagged ``planner_fault``, and the tables count them per strategy (``planner_faults``),
beside the hostile input the plausibility masks dropped (``implausible:*``).
"""

from __future__ import annotations

from typing import Dict, Optional, Sequence, Set, Tuple

import numpy as np
import pandas as pd

from navbench.analysis import plausible

TEAMS = {"blue": 0, "yellow": 1}  # team_t on the wire


def own_planners(manifest: Dict) -> Optional[Set[Tuple[int, str]]]:
    """(team, strategy) of every navbench-planner of the run, from the manifest's argv;
    None when the manifest does not say (a bare log)."""
    pairs = set()
    for argv in (manifest.get("argv") or {}).values():
        if not argv or not str(argv[0]).endswith("navbench-planner"):
            continue
        # each option -> the token after it
        options = dict(zip(argv[1:], argv[2:]))
        team, strategy = options.get("--team"), options.get("--strategy")
        if team in TEAMS and strategy:
            pairs.add((TEAMS[team], strategy))
    return pairs or None


def describe_first(telemetry: pd.DataFrame, samples: np.ndarray) -> str:
    """Where the first faulty cycle is and which bound it breaks, for the warning."""
    rows = np.flatnonzero(telemetry["planner_fault"].to_numpy())
    if not len(rows):
        return ""
    row = telemetry.iloc[rows[0]]
    start, count = int(row["sample_start"]), int(row["num_samples"])
    where = (
        f"first at utime {int(row['utime'])} us, team {int(row['team'])} robot "
        f"{int(row['robot_id'])} task {int(row['task_id'])} ({row['strategy']})"
    )
    part = samples[start : start + count]
    if len(part):
        far = np.maximum(np.abs(part[:, 1]), np.abs(part[:, 2]))
        k = int(np.argmax(far))
        t, x, y, vx, vy = part[k]
        where += (
            f": plan sample {t:.2f} s ahead at ({x:.2f}, {y:.2f}) m, "
            f"{float(np.hypot(vx, vy)):.2f} m/s"
        )
    return where + (
        f" (bounds: {plausible.POSITION_LIMIT_M} m from the centre, "
        f"{plausible.SPEED_LIMIT_MPS} m/s)"
    )


def task_counts(tasks: pd.DataFrame, telemetry: pd.DataFrame) -> list:
    """Per task: its cycles (``telemetry_rows``) that are planner faults."""
    flags = (
        telemetry["planner_fault"].to_numpy()
        if "planner_fault" in telemetry
        else np.zeros(len(telemetry), dtype=bool)
    )
    return [int(flags[np.asarray(rows, dtype=np.int64)].sum()) for rows in tasks["telemetry_rows"]]


def table(flags: Dict[str, np.ndarray], order: Sequence[str]) -> pd.DataFrame:
    """Per strategy: its planning cycles and how many were planner faults. Hostile input
    (dropped, and of no strategy) is counted apart: the accounting's ``hostile_dropped``."""
    rows = []
    for name in order:
        values = np.asarray(flags.get(name, np.zeros(0, dtype=bool)), dtype=bool)
        rows.append(
            {
                "strategy": name,
                "cycles": int(len(values)),
                "planner_faults": int(values.sum()),
                "per_1000_cycles": 1000.0 * values.mean() if len(values) else float("nan"),
            }
        )
    return pd.DataFrame(rows, columns=["strategy", "cycles", "planner_faults", "per_1000_cycles"])
