"""Checks shared by the scenario tests: every target of a scenario document is feasible."""

from __future__ import annotations

import math

from navbench.scenarios import space


def targets(doc):
    for task in doc["measured"][0]["tasks"]:
        yield task["start"], task["target"]
        for change in task.get("changes") or []:
            yield None, change["target"]


def assert_feasible(doc, params):
    fld = space.Field.by_division(doc["field"]["division"])
    feas = space.Feasibility(params)
    robots = {r["robot"]: tuple(r["at"][:2]) for r in doc["robots"]}
    if doc["others"] == "marking":
        for wave in doc["marking"]["waves"]:
            for q in wave:
                d = -fld.defense_signed_distance("blue", q)
                assert params.risk_inner_m + fld.robot_radius_m <= d <= params.risk_outer_m
                assert feas.in_field(q) and feas.clear_of_defense(q)
        return 0
    obstacles = [q for name, q in robots.items() if name != "blue 0"]
    count = 0
    for start, target in targets(doc):
        q = tuple(target[:2])
        assert feas.in_field(q), q
        assert feas.clear_of_defense(q), q
        assert all(math.dist(q, o) >= params.robot_clearance_m for o in obstacles), q
        if start is not None:
            d = math.dist(start, q)
            lo, hi = params.start_distance_bounds_m
            assert lo - 1e-3 <= d <= hi + 1e-3
        count += 1
    return count
