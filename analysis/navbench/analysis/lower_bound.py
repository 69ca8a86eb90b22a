"""The physical lower bound of a task: the obstacle-free time-optimal duration from its true
start state to its last target at rest, asked of the planner's query tool (navbench-traj)
once for a whole batch of tasks (docs/metrics.md, "time over the bound")."""

from __future__ import annotations

import json
import subprocess
import warnings
from pathlib import Path
from typing import Dict, List, Optional, Sequence

import numpy as np
import pandas as pd

DEFAULT_LIMITS = {"vmax": 3.0, "amax": 3.0, "brake": 3.0}


def bound_queries(tasks: pd.DataFrame, limits: Optional[Dict] = None) -> List[dict]:
    """One navbench-traj query per task: truth start state -> last target at rest."""
    limits = {**DEFAULT_LIMITS, **(limits or {})}
    return [
        {
            "start": {"p": [t.truth_start_x, t.truth_start_y], "v": [t.start_vx, t.start_vy]},
            "target": {"p": [t.target_x, t.target_y], "v": [0.0, 0.0]},
            "limits": limits,
            "obstacles": [],
            "strategy": "bangbang",
        }
        for t in tasks.itertuples()
    ]


def lower_bounds(queries: Sequence[dict], tool: Optional[Path]) -> np.ndarray:
    """Obstacle-free time-optimal durations, s, from ONE navbench-traj process; NaN (with a
    warning) when the tool is missing or a line fails."""
    out = np.full(len(queries), np.nan)
    if not queries:
        return out
    if tool is None or not Path(tool).exists():
        warnings.warn(
            f"navbench-traj not found ({tool}); the lower bound column is NaN", stacklevel=2
        )
        return out
    payload = "".join(json.dumps(q) + "\n" for q in queries)
    done = subprocess.run([str(tool)], input=payload, capture_output=True, text=True, check=False)
    lines = done.stdout.splitlines()
    if len(lines) != len(queries):
        warnings.warn(
            f"navbench-traj answered {len(lines)} of {len(queries)} queries "
            f"(exit {done.returncode}: {done.stderr.strip()[:200]}); bound is NaN",
            stacklevel=2,
        )
        return out
    bad = 0
    for k, line in enumerate(lines):
        try:
            answer = json.loads(line)
            out[k] = float(answer["duration"])
        except (ValueError, KeyError, TypeError):
            bad += 1
    if bad:
        warnings.warn(f"navbench-traj: {bad} queries failed; their bound is NaN", stacklevel=2)
    return out
