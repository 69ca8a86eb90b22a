"""Seeded generator of coach scenarios from the thesis's Table 1 (scenarios/README.md,
"How the tasks are generated", which says which distribution serves which row and why).

* distances (to the goal at Start, after a Change Target): **truncated log-normal** on the
  distance bounds, solved so that the *truncated* distribution has the table's mean and
  std (draws.py);
* times (to the first change, between changes, last change to Finish): **log-normal** in
  whole 60 Hz frames, solved so that the frames have the table's mean and std;
* number of target changes (at least one): **1 + negative binomial**.

Redirected tasks are played against the generator's robot (robot.py, redirect.py): each
new target is placed from where that robot is when the change comes, and the last one
where it Finishes the drawn time later. Their once-per-task draws are stratified over the
file. The count and the gap are scaled by the factor of conflicts.py (Table 1's timing
rows do not add up); the completion at a change is an outcome, not a draw.

Every target is feasible: inside the field with a margin, outside both defense areas with
a clearance, clear of the obstacle robots' places, and within distance bounds.

Output is YAML written by hand with fixed formatting (3 decimals, mm), so the same seed
and parameters give identical bytes. The C++ loader (navbench-coach --check) is the
schema authority; this module only writes what it accepts.
"""

from __future__ import annotations

import math
from typing import List, Sequence, Tuple

import numpy as np

from navbench.scenarios.draws import draw_lognormal
from navbench.scenarios.model import Generated, Params, TaskSpec, Vec
from navbench.scenarios.redirect import FinishBalance, file_quantiles, redirected_task
from navbench.scenarios.space import Feasibility

OBSTACLES = [f"blue {i}" for i in range(1, 6)] + [f"yellow {i}" for i in range(6)]


def _place_robots(
    rng, feas: Feasibility, names: Sequence[str], taken: List[Vec], spacing: float, ok=None
) -> List[Tuple[str, Vec]]:
    placed = []
    for name in names:

        def free(q, extra=ok):
            return (
                feas.in_field(q)
                and feas.clear_of_defense(q)
                and all(math.dist(q, t) >= spacing for t in taken)
                and (extra is None or extra(q))
            )

        q = feas.random_point(rng, free)
        taken.append(q)
        placed.append((name, q))
    return placed


def _navigation(rng, params: Params, name: str, description: str, seed: int) -> Generated:
    feas = Feasibility(params)
    start = feas.random_point(rng, lambda q: feas.target_ok(q, []))
    robots = [("blue 0", start)]
    obstacles: List[Vec] = []
    if params.scene in (2, 3):
        placed = _place_robots(rng, feas, OBSTACLES, [start], params.obstacle_spacing_m)
        robots += placed
        obstacles = [q for _, q in placed]
    gen = Generated(name, description, seed, params, robots, measured="blue 0")
    here = start
    balance = FinishBalance()
    quantiles = file_quantiles(rng, params) if params.kind == "redirected" else []
    for i in range(params.tasks):
        mean, std = params.stat("start_distance_m")
        bounds = params.start_distance_bounds_m
        quantile = quantiles[i].start_distance_m if quantiles else None
        target, _ = feas.point_at(rng, here, mean, std, bounds, obstacles, quantile=quantile)
        task = TaskSpec(here, target, 0.0)
        if params.kind == "redirected":
            task = redirected_task(
                rng, params, feas, here, target, obstacles, balance, quantiles[i]
            )
        # Enough for the change schedule, then for the longest way to the final target
        # from anywhere the task led the robot.
        final = task.changes[-1].target if task.changes else task.target
        farthest_m = max(
            math.dist(q, final) for q in [here, task.target, *(c.target for c in task.changes)]
        )
        changes_s = sum(c.after_s for c in task.changes)
        task.timeout_s = round(
            params.timeout_base_s + params.timeout_per_m_s * farthest_m + changes_s, 1
        )
        gen.tasks.append(task)
        here = task.changes[-1].target if task.changes else task.target
    if params.scene == 3:
        for _ in range(params.swaps):
            after_s = round(
                draw_lognormal(rng, params.swap_interval_mean_s, params.swap_interval_std_s), 3
            )
            a, b = rng.choice(len(OBSTACLES), size=2, replace=False)
            gen.swaps.append((after_s, OBSTACLES[int(a)], OBSTACLES[int(b)]))
    return gen


def _marking(rng, params: Params, name: str, description: str, seed: int) -> Generated:
    feas = Feasibility(params)
    fld = feas.field
    if params.tasks % params.defenders != 0:
        raise ValueError(
            f"marking: tasks ({params.tasks}) must be a multiple of defenders "
            f"({params.defenders})"
        )

    def in_risk_zone(q: Vec) -> bool:
        d = -fld.defense_signed_distance("blue", q)  # outside distance to the blue area
        return params.risk_inner_m + fld.robot_radius_m <= d <= params.risk_outer_m

    defenders = [f"blue {i}" for i in range(params.defenders)]
    attackers = [f"yellow {i}" for i in range(params.defenders)]
    taken: List[Vec] = []
    robots = _place_robots(rng, feas, attackers, taken, params.attacker_spacing_m, in_risk_zone)
    robots = (
        _place_robots(
            rng,
            feas,
            defenders,
            taken,
            params.attacker_spacing_m,
            lambda q: -fld.defense_signed_distance("blue", q) <= 1.0,
        )
        + robots
    )
    gen = Generated(
        name, description, seed, params, robots, defenders=defenders, attackers=attackers
    )
    for _ in range(params.tasks // params.defenders):
        wave: List[Vec] = []
        for _ in attackers:
            wave.append(
                feas.random_point(
                    rng,
                    lambda q, wave=wave: (
                        in_risk_zone(q)
                        and feas.in_field(q)
                        and all(math.dist(q, w) >= params.attacker_spacing_m for w in wave)
                    ),
                )
            )
        gen.waves.append(wave)
    return gen


def generate(params: Params, seed: int, name: str, description: str = "") -> Generated:
    if params.kind not in ("simple", "redirected", "marking"):
        raise ValueError(f"unknown kind {params.kind!r} (expected simple, redirected or marking)")
    if params.kind != "marking" and params.scene not in (1, 2, 3):
        raise ValueError(f"scene must be 1, 2 or 3, got {params.scene}")
    if params.tasks < 1:
        raise ValueError("tasks must be >= 1")
    rng = np.random.default_rng(seed)
    if params.kind == "marking":
        return _marking(rng, params, name, description, seed)
    return _navigation(rng, params, name, description, seed)
