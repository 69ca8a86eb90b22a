"""The Table 1 statistics a scenario file realises (``navbench scenarios stats``), next to
the thesis's, with their ratio.

What the file fixes (distance at Start, the change times and count) is read from it. What
depends on where the robot is (completion at a change, distance on leaving a change) and
when it Finishes (total time, last change to Finish) is what the generator's robot
(robot.py) does with the file's targets: the file's promise, not a run's outcome (a run's
are the `tables` command's Table 1)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict, List, Optional

import numpy as np

from navbench.scenarios.model import TABLE1, Params
from navbench.scenarios.redirect import completion, replay
from navbench.scenarios.robot import RobotModel

# where each row's values come from: the file itself, or the generator's robot on it
SOURCE = {
    "total_time_s": "model",
    "change_to_finish_s": "model",
    "completion_at_change": "model",
    "start_distance_m": "file",
    "change_distance_m": "model",
    "first_change_s": "file",
    "between_changes_s": "file",
    "num_changes": "file",
}


def file_model(doc: dict, params: Optional[Params] = None) -> RobotModel:
    """The generator's robot with the file's robot_limits."""
    params = params or Params()
    limits = doc.get("robot_limits") or {}
    return RobotModel(
        float(limits.get("vmax_mps", params.vmax_mps)),
        float(limits.get("accel_mps2", params.accel_mps2)),
        float(limits.get("brake_mps2", params.brake_mps2)),
        params.frame_s,
        params.response_s,
        finish_latency_s=params.finish_latency_s,
    )


def _task_samples(model: RobotModel, task: dict, out: Dict[str, List[float]]) -> None:
    start, target = task["start"][:2], task["target"][:2]
    changes = task.get("changes") or []
    out["start_distance_m"].append(math.dist(start, target))
    done = replay(model, start, target, changes)
    targets = [tuple(target)] + [tuple(c["target"][:2]) for c in changes]
    previous_frame = 0
    for k, frame in enumerate(done.change_frames):
        key = "first_change_s" if k == 0 else "between_changes_s"
        out[key].append((frame - previous_frame) * model.frame_s)
        previous_frame = frame
        share = completion(done.positions[k], targets[k], done.positions[k + 1])
        if share is not None:
            out["completion_at_change"].append(share)
        out["change_distance_m"].append(math.dist(targets[k + 1], done.positions[k + 1]))
    if changes:
        out["num_changes"].append(float(len(changes)))
    if done.finish_frame is not None:
        out["total_time_s"].append(done.finish_frame * model.frame_s)
        if changes:
            out["change_to_finish_s"].append(
                (done.finish_frame - done.change_frames[-1]) * model.frame_s
            )


def scenario_samples(doc: dict) -> Dict[str, List[float]]:
    """The Table 1 parameters of a scenario file, one sample per task or change (times
    in whole frames, as the coach plays them)."""
    samples: Dict[str, List[float]] = {key: [] for key in TABLE1}
    model = file_model(doc)
    for measured in doc.get("measured") or []:
        for task in measured["tasks"]:
            _task_samples(model, task, samples)
    return samples


@dataclass(frozen=True)
class StatsRow:
    key: str
    label: str
    source: str  # file | model
    n: int
    mean: Optional[float]
    std: Optional[float]
    thesis_mean: float
    thesis_std: float

    @property
    def ratio(self) -> Optional[float]:
        """Realised mean over the thesis's mean."""
        return None if self.mean is None else self.mean / self.thesis_mean


def stats_rows(doc: dict) -> List[StatsRow]:
    """One row per Table 1 parameter, in the table's order."""
    samples = scenario_samples(doc)
    rows = []
    for key, (mean, std, label) in TABLE1.items():
        arr = np.asarray(samples[key], dtype=float)
        if len(arr):
            spread = float(arr.std(ddof=1)) if len(arr) > 1 else 0.0
            rows.append(
                StatsRow(key, label, SOURCE[key], len(arr), float(arr.mean()), spread, mean, std)
            )
        else:
            rows.append(StatsRow(key, label, SOURCE[key], 0, None, None, mean, std))
    return rows
