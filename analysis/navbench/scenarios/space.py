"""Where things may go: the SSL field, millimetre rounding, and the feasibility of targets
and placements (inside the field with a margin, outside both defense areas, clear of the
obstacle robots)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Sequence, Tuple

import numpy as np

from navbench.scenarios.draws import bounded_at, draw_bounded
from navbench.scenarios.model import GenerationError, Params, Vec


@dataclass(frozen=True)
class Field:
    """SSL field geometry, the same numbers as common/include/navbench/common/field.hpp."""

    division: str = "B"
    length_m: float = 9.0
    width_m: float = 6.0
    defense_width_m: float = 2.0
    defense_depth_m: float = 1.0
    robot_radius_m: float = 0.09

    @staticmethod
    def by_division(division: str) -> "Field":
        if division == "B":
            return Field()
        if division == "A":
            return Field("A", 12.0, 9.0, 3.6, 1.8)
        raise ValueError(f"unknown field division {division!r} (expected A or B)")

    def defense_signed_distance(self, team: str, p: Vec) -> float:
        """Positive inside `team`'s defense area (blue defends negative x); as in C++."""
        x = p[0] if team == "blue" else -p[0]
        y = p[1]
        inner_x = -self.length_m / 2 + self.defense_depth_m
        to_front = inner_x - x
        to_side = self.defense_width_m / 2 - abs(y)
        if to_front >= 0 and to_side >= 0:
            return min(to_front, to_side)
        return -math.hypot(max(0.0, -to_front), max(0.0, -to_side))


def mm(value: float) -> float:
    """Rounded to the millimetre the file stores (and never -0.0)."""
    return round(value, 3) + 0.0


def mm_point(p: Sequence[float]) -> Vec:
    return (mm(p[0]), mm(p[1]))


class Feasibility:
    def __init__(self, params: Params):
        self.p = params
        self.field = Field.by_division(params.division)

    def in_field(self, q: Vec, margin: Optional[float] = None) -> bool:
        m = self.p.field_margin_m if margin is None else margin
        return abs(q[0]) <= self.field.length_m / 2 - m and abs(q[1]) <= self.field.width_m / 2 - m

    def clear_of_defense(self, q: Vec, clearance: Optional[float] = None) -> bool:
        c = self.p.defense_clearance_m if clearance is None else clearance
        limit = -(self.field.robot_radius_m + c)
        return all(
            self.field.defense_signed_distance(team, q) <= limit for team in ("blue", "yellow")
        )

    def target_ok(self, q: Vec, obstacles: Sequence[Vec]) -> bool:
        return (
            self.in_field(q)
            and self.clear_of_defense(q)
            and all(math.dist(q, o) >= self.p.robot_clearance_m for o in obstacles)
        )

    def random_point(self, rng: np.random.Generator, ok) -> Vec:
        hl, hw = self.field.length_m / 2, self.field.width_m / 2
        for _ in range(100000):
            q = mm_point((rng.uniform(-hl, hl), rng.uniform(-hw, hw)))
            if ok(q):
                return q
        raise GenerationError("no feasible random point in 100000 tries")

    def point_at(
        self,
        rng: np.random.Generator,
        origin: Vec,
        mean: float,
        std: float,
        bounds: Tuple[float, float],
        obstacles: Sequence[Vec],
        heading: Optional[Tuple[float, float]] = None,
        quantile: Optional[float] = None,
    ) -> Tuple[Vec, float]:
        """A feasible point a log-normal distance from `origin`, in a random direction:
        uniform, or with `heading` = (angle, spread) normal around that angle (rad) for
        the first half of the directions tried at each distance, uniform after.

        With `quantile` (stratified draws) the distance is that quantile's, looked for in
        every direction and shortened by 5 % at a time only when no direction fits (a
        fresh draw instead would lose the long distances the field cannot hold, and with
        them a sixth of the mean); without, a distance with no fitting direction among
        32 is drawn again."""
        if quantile is not None:
            distance = bounded_at(quantile, mean, std, bounds)
            while distance >= bounds[0]:
                q = self._any_direction(rng, origin, distance, obstacles, heading)
                if q is not None:
                    return q, math.dist(origin, q)
                distance *= 0.95
        for _ in range(2000):
            distance = draw_bounded(rng, mean, std, bounds)
            q = self._random_direction(rng, origin, distance, obstacles, heading)
            if q is not None:
                return q, math.dist(origin, q)
        raise GenerationError(f"no feasible target around {origin} in 2000 distance draws")

    def _random_direction(self, rng, origin: Vec, distance: float, obstacles, heading):
        for attempt in range(32):
            if heading is not None and attempt < 16:
                angle = heading[0] + heading[1] * rng.standard_normal()
            else:
                angle = rng.uniform(-math.pi, math.pi)
            q = mm_point(
                (origin[0] + distance * math.cos(angle), origin[1] + distance * math.sin(angle))
            )
            if self.target_ok(q, obstacles):
                return q
        return None

    def _any_direction(self, rng, origin: Vec, distance: float, obstacles, heading):
        """32 random directions, then every degree from a random start."""
        q = self._random_direction(rng, origin, distance, obstacles, heading)
        if q is not None:
            return q
        offset = rng.uniform(0.0, 2.0 * math.pi)
        for i in range(360):
            angle = offset + math.radians(i)
            q = mm_point(
                (origin[0] + distance * math.cos(angle), origin[1] + distance * math.sin(angle))
            )
            if self.target_ok(q, obstacles):
                return q
        return None
