"""Redirected tasks: the target changes of one task, placed against the generator's robot
(robot.py), and the same robot replaying a file's task (what realised.py reports).

The robot starts at rest on the task's start and acts on each target as the coach issues
it. A change comes a drawn number of frames after the previous one; the new target lies
a drawn distance from where the robot is then. The last change is different: its target
goes where the robot can Finish a drawn time later (Table 1's 0.35 s from the last
Change Target to Finish), found by bisection along a random direction from the point
where the robot would come to rest.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import List, Optional, Sequence

from navbench.scenarios.draws import draw_change_count, draw_frames
from navbench.scenarios.model import Change, Params, TaskSpec, Vec
from navbench.scenarios.robot import ModelRun, RobotModel, stopping_point
from navbench.scenarios.space import Feasibility, mm_point

BISECTION_STEPS = 16
LAST_TARGET_REACH_M = 4.0  # the farthest the last target is looked for from the rest point


def after_s_of(frames: int, frame_s: float) -> float:
    """`after_s` for a change `frames` frames after the previous one: the time rounded
    down to the millisecond the file keeps, so that the coach (which fires on the first
    frame at or after it) fires on exactly that frame."""
    return math.floor(frames * frame_s * 1000.0 + 1e-6) / 1000.0


def frames_of(after_s: float, frame_s: float) -> int:
    """The frames after which the coach fires a change due `after_s` after the previous
    target (the first frame at or after it, and never the same frame)."""
    return max(1, int(math.ceil(after_s / frame_s - 1e-9)))


def completion(previous_at: Vec, target: Vec, now_at: Vec) -> Optional[float]:
    """1 - |target - now| / |target - previous|: Table 1's completion toward `target`,
    set when the robot was at `previous_at` (metrics.table1_quantities' formula)."""
    before = math.dist(target, previous_at)
    return None if before <= 0 else 1.0 - math.dist(target, now_at) / before


def _last_target(
    rng, run: ModelRun, frames: int, feas: Feasibility, obstacles: Sequence[Vec]
) -> Optional[Vec]:
    """A feasible target the robot Finishes about `frames` frames after it is issued
    now (sooner is impossible when even its rest point takes longer: then that point)."""
    rest = mm_point(stopping_point(run))
    at_rest = run.frames_to_finish(rest)
    if at_rest is not None and at_rest >= frames and feas.target_ok(rest, obstacles):
        return rest
    for _ in range(64):
        angle = rng.uniform(-math.pi, math.pi)
        ux, uy = math.cos(angle), math.sin(angle)
        lo, hi = 0.0, LAST_TARGET_REACH_M
        for _ in range(BISECTION_STEPS):
            s = (lo + hi) / 2
            took = run.frames_to_finish(mm_point((rest[0] + s * ux, rest[1] + s * uy)))
            if took is not None and took <= frames:
                lo = s
            else:
                hi = s
        q = mm_point((rest[0] + lo * ux, rest[1] + lo * uy))
        if feas.target_ok(q, obstacles):
            return q
    return None


def redirected_task(
    rng, params: Params, feas: Feasibility, here: Vec, target: Vec, obstacles: Sequence[Vec]
) -> TaskSpec:
    """The changes of one task from `here` (the robot at rest) to its first `target`."""
    scale = params.resolved_timing_scale()
    frame_s = params.frame_s

    def scaled(key: str):
        mean, std = params.stat(key)
        return scale * mean, scale * std

    run = ModelRun(params.robot_model(), here)
    run.issue(target)
    count = draw_change_count(rng, *scaled("num_changes"), params.max_changes)
    task = TaskSpec(here, target, 0.0)
    set_at, current = here, target
    for k in range(count):
        frames = draw_frames(rng, *scaled("first_change_s" if k == 0 else "between_changes_s"), frame_s)
        run.advance_to(run.frame + frames)
        at = run.position
        new = None
        if k == count - 1:
            new = _last_target(rng, run, draw_frames(rng, *scaled("change_to_finish_s"), frame_s), feas, obstacles)
        if new is None:
            d_mean, d_std = params.stat("change_distance_m")
            new, _ = feas.point_at(rng, at, d_mean, d_std, params.change_distance_bounds_m, obstacles)
        done = completion(set_at, current, at)
        shown = round(min(1.0, max(0.0, done if done is not None else 0.0)), 3)
        task.changes.append(Change(after_s_of(frames, frame_s), shown, new))
        run.issue(new)
        set_at, current = at, new
    return task


@dataclass
class Replayed:
    """A task as the generator's robot does it: its position at each change and the
    frame of its Finish (None: not within 30 s of the last target)."""

    change_frames: List[int]
    positions: List[Vec]  # at the start, then at each change
    finish_frame: Optional[int]


def replay(model: RobotModel, start: Vec, target: Vec, changes: Sequence[dict]) -> Replayed:
    """A file's task (its `changes` as in the YAML) played by the generator's robot."""
    run = ModelRun(model, (float(start[0]), float(start[1])))
    run.issue((float(target[0]), float(target[1])))
    frames: List[int] = []
    positions: List[Vec] = [run.position]
    for change in changes:
        run.advance_to(run.frame + frames_of(float(change["after_s"]), model.frame_s))
        frames.append(run.frame)
        positions.append(run.position)
        run.issue((float(change["target"][0]), float(change["target"][1])))
    return Replayed(frames, positions, run.run_to_finish())
