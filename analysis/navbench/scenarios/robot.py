"""The generator's robot: what the generator assumes a navigating robot does between the
coach's frames, so that it can place each new target relative to where the robot will
be, and say what a scenario file asks for (scenarios/README.md, "The robot model").

A point mass with the scenario's limits drives straight at the target in force, as fast
as it can while still able to stop there (speed <= sqrt(2 * brake * distance)), its
velocity ramping by at most accel (brake when the change opposes the motion) per second,
as the simulator's on-board controller does. A new target takes effect `response_s`
after the coach issues it (the loop's latency: vision, planning, actuation). Finish is
the planner's rule: within `finish_tolerance_m` of the last target, slower than
`finish_speed_mps`. There are no obstacles: it is the robot the table's times assume,
not any strategy, and a run's own times are measured by the analysis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import List, Optional, Tuple

Vec = Tuple[float, float]


@dataclass(frozen=True)
class RobotModel:
    vmax_mps: float = 3.0
    accel_mps2: float = 3.0
    brake_mps2: float = 3.0
    # the coach's frame (the simulator's 60 Hz): changes and Finish happen on frames
    frame_s: float = 1.0 / 60.0
    # from the coach issuing a target to the robot acting on it, s (the generator's value,
    # and why, is model.Params.response_s)
    response_s: float = 0.08
    finish_tolerance_m: float = 0.03
    finish_speed_mps: float = 0.2
    # from the rule holding to the coach ending the task, s (model.Params.finish_latency_s)
    finish_latency_s: float = 0.15


def _frames(seconds: float, model: RobotModel) -> int:
    return int(math.ceil(seconds / model.frame_s - 1e-9))


@dataclass
class ModelRun:
    """One robot under the model, stepped one coach frame at a time."""

    model: RobotModel
    position: Vec
    velocity: Vec = (0.0, 0.0)
    frame: int = 0
    target: Optional[Vec] = None  # the target the robot acts on
    # (frame from which it acts on it, target), in issue order
    pending: List[Tuple[int, Vec]] = field(default_factory=list)
    last_issued: Optional[Vec] = None

    @property
    def time_s(self) -> float:
        return self.frame * self.model.frame_s

    def copy(self) -> "ModelRun":
        return ModelRun(
            self.model,
            self.position,
            self.velocity,
            self.frame,
            self.target,
            list(self.pending),
            self.last_issued,
        )

    def issue(self, target: Vec) -> None:
        """The coach issues `target` on the current frame."""
        self.pending.append((self.frame + _frames(self.model.response_s, self.model), target))
        self.last_issued = target

    def step(self) -> None:
        m = self.model
        while self.pending and self.pending[0][0] <= self.frame:
            self.target = self.pending.pop(0)[1]
        vx, vy = self.velocity
        want_x = want_y = 0.0
        if self.target is not None:
            ex, ey = self.target[0] - self.position[0], self.target[1] - self.position[1]
            distance = math.hypot(ex, ey)
            if distance > 1e-9:
                speed = min(m.vmax_mps, math.sqrt(2.0 * m.brake_mps2 * distance))
                want_x, want_y = ex / distance * speed, ey / distance * speed
        dvx, dvy = want_x - vx, want_y - vy
        limit = (m.brake_mps2 if dvx * vx + dvy * vy < 0 else m.accel_mps2) * m.frame_s
        change = math.hypot(dvx, dvy)
        if change > limit:
            dvx, dvy = dvx * limit / change, dvy * limit / change
        vx, vy = vx + dvx, vy + dvy
        self.velocity = (vx, vy)
        self.position = (self.position[0] + vx * m.frame_s, self.position[1] + vy * m.frame_s)
        self.frame += 1

    def advance_to(self, frame: int) -> None:
        while self.frame < frame:
            self.step()

    def finished(self) -> bool:
        """The planner's Finish rule on the last issued target (and the robot acts on it)."""
        m = self.model
        if self.last_issued is None or self.pending or self.target != self.last_issued:
            return False
        return (
            math.dist(self.position, self.target) <= m.finish_tolerance_m
            and math.hypot(*self.velocity) < m.finish_speed_mps
        )

    def run_to_finish(self, max_s: float = 30.0) -> Optional[int]:
        """Steps until Finish; the frame of the Finish, or None after `max_s`."""
        end = self.frame + int(max_s / self.model.frame_s)
        while self.frame < end:
            if self.finished():
                return self.frame + _frames(self.model.finish_latency_s, self.model)
            self.step()
        return None

    def frames_to_finish(self, target: Vec, max_s: float = 30.0) -> Optional[int]:
        """Frames from now to Finish if `target` is issued now (this run is unchanged)."""
        trial = self.copy()
        trial.issue(target)
        done = trial.run_to_finish(max_s)
        return None if done is None else done - self.frame


def stopping_point(run: ModelRun) -> Vec:
    """Where the robot comes to rest if the coach issues a target there now: it acts on
    its old target for the response time, then brakes straight (the first guess for a
    target reached soon)."""
    m = run.model
    ahead = run.copy()
    ahead.advance_to(run.frame + _frames(m.response_s, m))
    vx, vy = ahead.velocity
    speed = math.hypot(vx, vy)
    if speed < 1e-9:
        return ahead.position
    travel = speed * speed / (2.0 * m.brake_mps2)
    return (ahead.position[0] + vx / speed * travel, ahead.position[1] + vy / speed * travel)
