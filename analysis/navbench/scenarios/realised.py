"""The Table 1 statistics a scenario file realises (``navbench scenarios stats``), next to
the thesis's."""

from __future__ import annotations

import math
from typing import Dict, List, Optional, Tuple

import numpy as np

from navbench.scenarios.model import TABLE1


def scenario_samples(doc: dict) -> Dict[str, List[float]]:
    """The Table 1 parameters a scenario file fixes, one sample per task or change."""
    samples: Dict[str, List[float]] = {
        k: []
        for k in (
            "start_distance_m",
            "change_distance_m",
            "first_change_s",
            "between_changes_s",
            "num_changes",
            "completion_at_change",
        )
    }
    for measured in doc.get("measured") or []:
        for task in measured["tasks"]:
            start = task["start"][:2]
            target = task["target"][:2]
            samples["start_distance_m"].append(math.dist(start, target))
            changes = task.get("changes") or []
            if changes:
                samples["num_changes"].append(len(changes))
            previous, current = start, target
            for k, change in enumerate(changes):
                samples["first_change_s" if k == 0 else "between_changes_s"].append(
                    float(change["after_s"])
                )
                completion = change.get("completion")
                if completion is None:
                    robot_at = current  # unknown: the change distance from the old target
                else:
                    samples["completion_at_change"].append(float(completion))
                    robot_at = [
                        previous[i] + completion * (current[i] - previous[i]) for i in range(2)
                    ]
                new = change["target"][:2]
                samples["change_distance_m"].append(math.dist(robot_at, new))
                previous, current = robot_at, new
    return samples


def stats_rows(doc: dict) -> List[Tuple[str, int, Optional[float], Optional[float], float, float]]:
    """(label, n, realised mean, realised std, thesis mean, thesis std) per Table 1 row."""
    samples = scenario_samples(doc)
    rows = []
    for key, (mean, std, label) in TABLE1.items():
        values = samples.get(key)
        if values:
            arr = np.asarray(values, dtype=float)
            rows.append(
                (
                    label,
                    len(arr),
                    float(arr.mean()),
                    float(arr.std(ddof=1)) if len(arr) > 1 else 0.0,
                    mean,
                    std,
                )
            )
        else:
            rows.append((label, 0, None, None, mean, std))
    return rows
