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
from typing import List, Optional, Sequence, Tuple

from navbench.scenarios.draws import change_count_at, frames_at, stratified_quantiles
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
    return _soonest_near(run, rest, feas, obstacles)


def _soonest_near(run: ModelRun, rest: Vec, feas: Feasibility, obstacles) -> Optional[Vec]:
    """The feasible point near the rest point the robot Finishes at soonest (the rest
    point itself is off the field or next to an obstacle)."""
    best, best_frames = None, None
    for radius in (0.1, 0.2, 0.4, 0.8, 1.6):
        for i in range(16):
            angle = 2.0 * math.pi * i / 16
            q = mm_point((rest[0] + radius * math.cos(angle), rest[1] + radius * math.sin(angle)))
            if not feas.target_ok(q, obstacles):
                continue
            took = run.frames_to_finish(q)
            if took is not None and (best_frames is None or took < best_frames):
                best, best_frames = q, took
        if best is not None:
            return best
    return None


def _heading(run: ModelRun, params: Params):
    """(angle, spread) around which the next target is drawn: the robot's direction of
    motion (toward its target when nearly still); None for uniform directions."""
    if params.heading_spread_rad is None:
        return None
    vx, vy = run.velocity
    if math.hypot(vx, vy) < 0.1 and run.last_issued is not None:
        vx, vy = run.last_issued[0] - run.position[0], run.last_issued[1] - run.position[1]
    if math.hypot(vx, vy) < 1e-9:
        return None
    return math.atan2(vy, vx), params.heading_spread_rad


@dataclass
class FinishBalance:
    """Frames the last changes so far Finished later than the row's mean, over a file.

    The robot cannot Finish sooner than its response, the rule and the coach allow (8
    frames from rest) nor than it can brake, so short draws come out longer; asking the
    next tasks for that much less keeps the file's mean time from the last change to
    Finish on the row's mean (long draws are met exactly)."""

    owed_frames: float = 0.0

    def ask(self, drawn: int) -> int:
        return max(1, int(round(drawn - self.owed_frames)))

    def settle(self, mean_frames: float, took: Optional[int]) -> None:
        if took is not None:
            self.owed_frames += took - mean_frames


@dataclass(frozen=True)
class TaskQuantiles:
    """Where in their distributions a task's draws fall: its distance at Start, count,
    first change and last change to Finish, and one quantile per gap and per distance
    on leaving a change (file_quantiles stratifies them)."""

    start_distance_m: float
    num_changes: float
    first_change_s: float
    change_to_finish_s: float
    gaps: Tuple[float, ...]
    distances: Tuple[float, ...]  # on leaving each change (the last one's is unused)


def file_quantiles(rng, params: Params) -> List[TaskQuantiles]:
    """Stratified quantiles (draws.stratified_quantiles) for a file's redirected tasks:
    each once-per-task row over the tasks, the gaps and the distances over all the
    file's gaps and changes (a task's distances in decreasing order)."""
    scale = params.resolved_timing_scale()
    mean, std = params.stat("num_changes")
    start_u, count_u, first_u, last_u = (stratified_quantiles(rng, params.tasks) for _ in range(4))
    counts = [
        change_count_at(float(u), scale * mean, scale * std, params.max_changes) for u in count_u
    ]
    gap_u = iter(stratified_quantiles(rng, sum(counts) - len(counts)))
    distance_u = iter(stratified_quantiles(rng, sum(counts)))
    return [
        TaskQuantiles(
            float(start_u[i]),
            float(count_u[i]),
            float(first_u[i]),
            float(last_u[i]),
            tuple(float(next(gap_u)) for _ in range(counts[i] - 1)),
            # longest first: the robot closes in over the task (as on a moving ball) and
            # is slow enough at the last change to Finish soon after it
            tuple(sorted((float(next(distance_u)) for _ in range(counts[i])), reverse=True)),
        )
        for i in range(params.tasks)
    ]


def _last_change(rng, run: ModelRun, params: Params, quantile: float, balance, feas, obstacles):
    """The last target of a task (None: no target finishes in time; draw as any other)."""
    mean, std = params.stat("change_to_finish_s")
    drawn = frames_at(quantile, mean, std, params.frame_s)
    new = _last_target(rng, run, balance.ask(drawn), feas, obstacles)
    if new is not None:
        balance.settle(mean / params.frame_s, run.frames_to_finish(new))
    return new


def redirected_task(
    rng,
    params: Params,
    feas: Feasibility,
    here: Vec,
    target: Vec,
    obstacles: Sequence[Vec],
    balance: FinishBalance,
    quantiles: TaskQuantiles,
) -> TaskSpec:
    """The changes of one task from `here` (the robot at rest) to its first `target`;
    `balance` carries the last change's timing from task to task (FinishBalance)."""
    scale = params.resolved_timing_scale()
    frame_s = params.frame_s

    def scaled(key: str):
        mean, std = params.stat(key)
        return scale * mean, scale * std

    run = ModelRun(params.robot_model(), here)
    run.issue(target)
    count = change_count_at(quantiles.num_changes, *scaled("num_changes"), params.max_changes)
    task = TaskSpec(here, target, 0.0)
    set_at, current = here, target
    for k in range(count):
        if k == 0:
            frames = frames_at(quantiles.first_change_s, *params.stat("first_change_s"), frame_s)
        else:
            frames = frames_at(quantiles.gaps[k - 1], *scaled("between_changes_s"), frame_s)
        run.advance_to(run.frame + frames)
        at = run.position
        new = None
        if k == count - 1:
            u = quantiles.change_to_finish_s
            new = _last_change(rng, run, params, u, balance, feas, obstacles)
        if new is None:
            d_mean, d_std = params.stat("change_distance_m")
            heading = _heading(run, params)
            bounds = params.change_distance_bounds_m
            u = quantiles.distances[k]
            new, _ = feas.point_at(rng, at, d_mean, d_std, bounds, obstacles, heading, u)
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
