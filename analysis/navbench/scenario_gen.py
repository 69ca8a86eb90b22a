"""Seeded generator of coach scenarios from the thesis's Table 1 (scenarios/README.md).

Distributions (moments matched to Table 1; the std exceeds the mean, so no normal):

* distances (to the goal at Start, after a Change Target): **truncated log-normal** on the
  distance bounds (default 0.02 m to 8 m), with parameters solved so that the *truncated*
  distribution has the table's mean and std (a plain log-normal cut at the bounds would
  lose a third of the std to the cut tail);
* times (to the first change, between changes): **log-normal** with the table's mean and
  std;
* completion rate toward the goal when the target changes (a fraction in (0, 1)):
  **beta** with the table's mean and std;
* number of target changes of a redirected task (at least one): **1 + negative binomial**
  with mean 23 and the table's std, so the total has mean 24 and std 28.

The two times until Finish in Table 1 are outcomes of a run, not inputs: the statistics
report them as measured by the analysis, not here.

A change happens `after_s` after the previous target. The generator does not know where
the robot will be then; it assumes the robot has covered the drawn completion fraction of
the straight line to the current target, and puts the new target the drawn distance from
there. Every target is feasible: inside the field with a margin, outside both defense
areas with a clearance, clear of the obstacle robots' places, and within distance bounds
(draws outside the bounds or without a feasible direction are drawn again).

Output is YAML written by hand with fixed formatting (3 decimals, mm), so the same seed
and parameters give identical bytes. The C++ loader (navbench-coach --check) is the
schema authority; this module only writes what it accepts.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

FORMAT = "navbench-scenario/1"

# Table 1 of the thesis: parameter -> (mean, std, label).
TABLE1: Dict[str, Tuple[float, float, str]] = {
    "total_time_s": (3.95, 4.05, "total execution time until Finish (s)"),
    "change_to_finish_s": (0.35, 0.43, "time from Change Target to Finish (s)"),
    "completion_at_change": (0.89, 0.13, "completion rate toward the goal at Change Target"),
    "start_distance_m": (0.75, 1.25, "distance to goal at Start (m)"),
    "change_distance_m": (1.47, 1.43, "distance to goal on leaving Change Target (m)"),
    "first_change_s": (0.06, 0.12, "time to first Change Target (s)"),
    "between_changes_s": (0.10, 0.17, "time between Change Targets (s)"),
    "num_changes": (24.0, 28.0, "number of Change Targets"),
}

Vec = Tuple[float, float]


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


@dataclass(frozen=True)
class Params:
    """Everything a generated scenario depends on, besides the seed."""

    kind: str = "simple"  # simple | redirected | marking
    scene: int = 1  # 1 | 2 | 3 (simple and redirected)
    tasks: int = 100  # marking: waves = tasks / defenders
    division: str = "B"
    realism: str = "realistic"
    # targets and placements keep this far inside the field lines, m
    field_margin_m: float = 0.25
    # ... and this far outside the defense areas (robot body edge to area), m
    defense_clearance_m: float = 0.1
    # target to obstacle robot centre, m
    robot_clearance_m: float = 0.3
    # obstacle robots' placements apart from each other and from the measured robot, m
    obstacle_spacing_m: float = 0.5
    start_distance_bounds_m: Tuple[float, float] = (0.02, 8.0)
    change_distance_bounds_m: Tuple[float, float] = (0.02, 8.0)
    max_changes: int = 200
    # scene 3: log-normal time between swaps, s
    swap_interval_mean_s: float = 1.5
    swap_interval_std_s: float = 1.0
    swaps: int = 120
    # timeout = base + per metre to the final target from the farthest point of the task
    # + the scheduled change times
    timeout_base_s: float = 8.0
    timeout_per_m_s: float = 4.0
    # marking
    defenders: int = 4
    mark_distance_m: float = 0.3
    risk_inner_m: float = 0.3
    risk_outer_m: float = 1.2
    attacker_spacing_m: float = 0.6
    marking_timeout_s: float = 10.0
    referee: Tuple[Tuple[float, str], ...] = ()
    table1: Optional[Dict[str, Tuple[float, float, str]]] = None

    def stat(self, name: str) -> Tuple[float, float]:
        table = self.table1 or TABLE1
        mean, std, _ = table[name]
        return mean, std


class GenerationError(RuntimeError):
    """The parameters leave no feasible point (e.g. a margin larger than the field)."""


# ---- moment-matched draws -------------------------------------------------------------

def lognormal_params(mean: float, std: float) -> Tuple[float, float]:
    """(mu, sigma) of the log-normal with this mean and std."""
    if mean <= 0 or std <= 0:
        raise ValueError(f"log-normal needs mean > 0 and std > 0, got {mean}, {std}")
    sigma2 = math.log1p((std / mean) ** 2)
    return math.log(mean) - sigma2 / 2, math.sqrt(sigma2)


def beta_params(mean: float, std: float) -> Tuple[float, float]:
    """(a, b) of the beta distribution with this mean and std."""
    var = std * std
    if not 0 < mean < 1 or var >= mean * (1 - mean):
        raise ValueError(f"no beta distribution has mean {mean} and std {std}")
    k = mean * (1 - mean) / var - 1
    return mean * k, (1 - mean) * k


def _phi(z: np.ndarray) -> np.ndarray:
    return 0.5 * (1.0 + np.vectorize(math.erf)(z / math.sqrt(2.0)))


def truncated_lognormal_moments(mu, sigma, lo: float, hi: float):
    """Mean and std of log-normal(mu, sigma) restricted to [lo, hi] (arrays allowed)."""
    a, b = math.log(lo), math.log(hi)

    def partial(k: int):
        shift = k * sigma * sigma
        return np.exp(k * mu + k * k * sigma * sigma / 2) * (
            _phi((b - mu - shift) / sigma) - _phi((a - mu - shift) / sigma))

    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        mass = partial(0)
        m1 = partial(1) / mass
        m2 = partial(2) / mass
        return m1, np.sqrt(np.maximum(m2 - m1 * m1, 0.0))


@functools.lru_cache(maxsize=None)
def truncated_lognormal_params(mean: float, std: float, lo: float,
                               hi: float) -> Tuple[float, float]:
    """(mu, sigma) whose log-normal restricted to [lo, hi] has this mean and std.

    A refined grid search on the closed-form truncated moments; raises GenerationError
    when no log-normal comes within 1 % (the bounds are too tight for these moments).
    """
    mu_c, sigma_c, mu_span, sigma_span = math.log(mean), 2.5, 5.0, 2.45
    best = (mu_c, sigma_c)
    for _ in range(7):
        mus, sigmas = np.meshgrid(np.linspace(mu_c - mu_span, mu_c + mu_span, 81),
                                  np.linspace(max(0.02, sigma_c - sigma_span),
                                              sigma_c + sigma_span, 81))
        m1, sd = truncated_lognormal_moments(mus, sigmas, lo, hi)
        err = ((m1 - mean) / mean) ** 2 + ((sd - std) / std) ** 2
        err = np.where(np.isfinite(err), err, np.inf)
        i = np.unravel_index(int(np.argmin(err)), err.shape)
        mu_c, sigma_c = float(mus[i]), float(sigmas[i])
        best = (mu_c, sigma_c)
        mu_span /= 8
        sigma_span /= 8
    m1, sd = truncated_lognormal_moments(best[0], best[1], lo, hi)
    if abs(m1 - mean) > 0.01 * mean or abs(sd - std) > 0.01 * std:
        raise GenerationError(f"no log-normal on [{lo}, {hi}] has mean {mean} and std {std} "
                              f"(closest: {float(m1):.3f}, {float(sd):.3f})")
    return best


def negbin_params(mean: float, std: float) -> Tuple[float, float]:
    """(n, p) of numpy's negative binomial with this mean and std (needs var > mean)."""
    var = std * std
    if mean <= 0 or var <= mean:
        raise ValueError(f"negative binomial needs var > mean > 0, got mean {mean}, std {std}")
    n = mean * mean / (var - mean)
    return n, n / (n + mean)


def draw_lognormal(rng: np.random.Generator, mean: float, std: float) -> float:
    mu, sigma = lognormal_params(mean, std)
    return float(rng.lognormal(mu, sigma))


def draw_bounded(rng: np.random.Generator, mean: float, std: float,
                 bounds: Tuple[float, float]) -> float:
    """A draw of the truncated log-normal on `bounds` with this (truncated) mean and std."""
    mu, sigma = truncated_lognormal_params(mean, std, float(bounds[0]), float(bounds[1]))
    for _ in range(10000):
        value = float(rng.lognormal(mu, sigma))
        if bounds[0] <= value <= bounds[1]:
            return value
    raise GenerationError(f"no draw of log-normal({mean}, {std}) within {bounds} in 10000 tries")


def draw_change_count(rng: np.random.Generator, mean: float, std: float, cap: int) -> int:
    n, p = negbin_params(mean - 1.0, std)
    return min(cap, 1 + int(rng.negative_binomial(n, p)))


# ---- geometry -------------------------------------------------------------------------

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
        return (abs(q[0]) <= self.field.length_m / 2 - m and
                abs(q[1]) <= self.field.width_m / 2 - m)

    def clear_of_defense(self, q: Vec, clearance: Optional[float] = None) -> bool:
        c = self.p.defense_clearance_m if clearance is None else clearance
        limit = -(self.field.robot_radius_m + c)
        return all(self.field.defense_signed_distance(team, q) <= limit
                   for team in ("blue", "yellow"))

    def target_ok(self, q: Vec, obstacles: Sequence[Vec]) -> bool:
        return (self.in_field(q) and self.clear_of_defense(q) and
                all(math.dist(q, o) >= self.p.robot_clearance_m for o in obstacles))

    def random_point(self, rng: np.random.Generator, ok) -> Vec:
        hl, hw = self.field.length_m / 2, self.field.width_m / 2
        for _ in range(100000):
            q = mm_point((rng.uniform(-hl, hl), rng.uniform(-hw, hw)))
            if ok(q):
                return q
        raise GenerationError("no feasible random point in 100000 tries")

    def point_at(self, rng: np.random.Generator, origin: Vec, mean: float, std: float,
                 bounds: Tuple[float, float], obstacles: Sequence[Vec]) -> Tuple[Vec, float]:
        """A feasible point a log-normal distance from `origin`, in a random direction."""
        for _ in range(2000):
            distance = draw_bounded(rng, mean, std, bounds)
            for _ in range(32):
                angle = rng.uniform(-math.pi, math.pi)
                q = mm_point((origin[0] + distance * math.cos(angle),
                              origin[1] + distance * math.sin(angle)))
                if self.target_ok(q, obstacles):
                    return q, math.dist(origin, q)
        raise GenerationError(f"no feasible target around {origin} in 2000 distance draws")


# ---- scenario content -----------------------------------------------------------------

@dataclass
class Change:
    after_s: float
    completion: float
    target: Vec


@dataclass
class TaskSpec:
    start: Vec
    target: Vec
    timeout_s: float
    changes: List[Change] = field(default_factory=list)


@dataclass
class Generated:
    name: str
    description: str
    seed: int
    params: Params
    robots: List[Tuple[str, Vec]]  # ("blue 0", (x, y))
    measured: str = ""
    tasks: List[TaskSpec] = field(default_factory=list)
    swaps: List[Tuple[float, str, str]] = field(default_factory=list)
    defenders: List[str] = field(default_factory=list)
    attackers: List[str] = field(default_factory=list)
    waves: List[List[Vec]] = field(default_factory=list)


OBSTACLES = [f"blue {i}" for i in range(1, 6)] + [f"yellow {i}" for i in range(6)]


def _place_robots(rng, feas: Feasibility, names: Sequence[str], taken: List[Vec],
                  spacing: float, ok=None) -> List[Tuple[str, Vec]]:
    placed = []
    for name in names:
        def free(q, extra=ok):
            return (feas.in_field(q) and feas.clear_of_defense(q) and
                    all(math.dist(q, t) >= spacing for t in taken) and
                    (extra is None or extra(q)))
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
    for _ in range(params.tasks):
        mean, std = params.stat("start_distance_m")
        target, _ = feas.point_at(rng, here, mean, std, params.start_distance_bounds_m,
                                         obstacles)
        task = TaskSpec(here, target, 0.0)
        if params.kind == "redirected":
            count_mean, count_std = params.stat("num_changes")
            count = draw_change_count(rng, count_mean, count_std, params.max_changes)
            previous, current = here, target
            for k in range(count):
                t_mean, t_std = params.stat("first_change_s" if k == 0 else "between_changes_s")
                after_s = round(draw_lognormal(rng, t_mean, t_std), 3)
                c_mean, c_std = params.stat("completion_at_change")
                completion = round(float(rng.beta(*beta_params(c_mean, c_std))), 3)
                robot_at = (previous[0] + completion * (current[0] - previous[0]),
                            previous[1] + completion * (current[1] - previous[1]))
                d_mean, d_std = params.stat("change_distance_m")
                new, _ = feas.point_at(rng, robot_at, d_mean, d_std,
                                       params.change_distance_bounds_m, obstacles)
                task.changes.append(Change(after_s, completion, new))
                previous, current = robot_at, new
        # Enough for the change schedule, then for the longest way to the final target
        # from anywhere the task led the robot.
        final = task.changes[-1].target if task.changes else task.target
        farthest_m = max(math.dist(q, final)
                         for q in [here, task.target, *(c.target for c in task.changes)])
        changes_s = sum(c.after_s for c in task.changes)
        task.timeout_s = round(params.timeout_base_s + params.timeout_per_m_s * farthest_m +
                               changes_s, 1)
        gen.tasks.append(task)
        here = task.changes[-1].target if task.changes else task.target
    if params.scene == 3:
        for _ in range(params.swaps):
            after_s = round(draw_lognormal(rng, params.swap_interval_mean_s,
                                           params.swap_interval_std_s), 3)
            a, b = rng.choice(len(OBSTACLES), size=2, replace=False)
            gen.swaps.append((after_s, OBSTACLES[int(a)], OBSTACLES[int(b)]))
    return gen


def _marking(rng, params: Params, name: str, description: str, seed: int) -> Generated:
    feas = Feasibility(params)
    fld = feas.field
    if params.tasks % params.defenders != 0:
        raise ValueError(f"marking: tasks ({params.tasks}) must be a multiple of defenders "
                         f"({params.defenders})")

    def in_risk_zone(q: Vec) -> bool:
        d = -fld.defense_signed_distance("blue", q)  # outside distance to the blue area
        return params.risk_inner_m + fld.robot_radius_m <= d <= params.risk_outer_m

    defenders = [f"blue {i}" for i in range(params.defenders)]
    attackers = [f"yellow {i}" for i in range(params.defenders)]
    taken: List[Vec] = []
    robots = _place_robots(rng, feas, attackers, taken, params.attacker_spacing_m, in_risk_zone)
    robots = _place_robots(rng, feas, defenders, taken, params.attacker_spacing_m,
                           lambda q: -fld.defense_signed_distance("blue", q) <= 1.0) + robots
    gen = Generated(name, description, seed, params, robots, defenders=defenders,
                    attackers=attackers)
    for _ in range(params.tasks // params.defenders):
        wave: List[Vec] = []
        for _ in attackers:
            wave.append(feas.random_point(
                rng, lambda q: (in_risk_zone(q) and feas.in_field(q) and
                                all(math.dist(q, w) >= params.attacker_spacing_m for w in wave))))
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


# ---- YAML writer ----------------------------------------------------------------------

def _f(value: float) -> str:
    return f"{mm(value):.3f}"


def _p(q: Vec) -> str:
    return f"[{_f(q[0])}, {_f(q[1])}]"


def to_yaml(gen: Generated, command: str = "") -> str:
    p = gen.params
    out: List[str] = []
    out.append("# navbench coach scenario (format: scenarios/README.md).")
    out.append("# Generated by navbench.scenario_gen"
               + (f": {command}" if command else "") + ".")
    out.append("# Edit by hand if you like, then check it: navbench-coach --check FILE")
    out.append(f"format: {FORMAT}")
    out.append(f"name: {gen.name}")
    if gen.description:
        out.append(f'description: "{gen.description}"')
    out.append(f"seed: {gen.seed}")
    out.append(f"field: {{division: {p.division}}}")
    out.append(f"realism: {p.realism}")
    out.append("robot_limits: {vmax_mps: 3.0, accel_mps2: 3.0, brake_mps2: 3.0}")
    out.append("avoid_defense_areas: true")
    out.append("ball: [0.000, 0.000]")
    out.append("robots:")
    for robot, q in gen.robots:
        out.append(f"  - {{robot: {robot}, at: {_p(q)}}}")
    if p.kind == "marking":
        out.append("others: marking")
        out.append("marking:")
        out.append(f"  defenders: [{', '.join(gen.defenders)}]")
        out.append(f"  attackers: [{', '.join(gen.attackers)}]")
        out.append(f"  mark_distance_m: {p.mark_distance_m}")
        out.append(f"  risk_inner_m: {p.risk_inner_m}")
        out.append(f"  risk_outer_m: {p.risk_outer_m}")
        out.append(f"  task_timeout_s: {p.marking_timeout_s}")
        out.append("  waves:")
        for wave in gen.waves:
            out.append(f"    - [{', '.join(_p(q) for q in wave)}]")
    else:
        out.append(f"others: {'swap' if p.scene == 3 else 'static'}")
        out.append("measured:")
        out.append(f"  - robot: {gen.measured}")
        out.append("    tasks:")
        for task in gen.tasks:
            out.append(f"      - start: {_p(task.start)}")
            out.append(f"        target: {_p(task.target)}")
            out.append(f"        timeout_s: {task.timeout_s:.1f}")
            if task.changes:
                out.append("        changes:")
                for c in task.changes:
                    out.append(f"          - {{after_s: {c.after_s:.3f}, completion: "
                               f"{c.completion:.3f}, target: {_p(c.target)}}}")
        if gen.swaps:
            out.append("swaps:")
            out.append("  repeat: true")
            out.append("  schedule:")
            for after_s, a, b in gen.swaps:
                out.append(f"    - {{after_s: {after_s:.3f}, swap: [{a}, {b}]}}")
    if p.referee:
        out.append("referee:")
        for at_s, command_name in p.referee:
            out.append(f"  - {{at_s: {at_s}, command: {command_name}}}")
    return "\n".join(out) + "\n"


# ---- the committed scenarios ----------------------------------------------------------

SCENE_TEXT = {
    1: "scene 1: only the measured robot; the defense areas are the obstacles",
    2: "scene 2: the other 11 robots stand still at random places",
    3: "scene 3: the other 11 robots swap places at random",
}


def _preset(kind: str, scene: int, tasks: int, seed: int, **extra) -> Tuple[Params, int, str]:
    params = Params(kind=kind, scene=scene, tasks=tasks, **extra)
    if kind == "marking":
        text = (f"marking around the goal area: {params.defenders} yellow attackers move to "
                f"random points near the blue defense area, {params.defenders} blue defenders "
                "mark them")
    else:
        movement = ("simple movement (Start, Path Execution, Finish)" if kind == "simple"
                    else "redirected movement (target changes mid-way)")
        text = f"{movement}; {SCENE_TEXT[scene]}"
    return params, seed, text


# name (path under scenarios/, without .yaml) -> (params, seed, description)
PRESETS: Dict[str, Tuple[Params, int, str]] = {}
for _i, _scene in enumerate((1, 2, 3)):
    PRESETS[f"thesis/simple_scene{_scene}"] = _preset("simple", _scene, 100, 1101 + _i)
    PRESETS[f"thesis/redirected_scene{_scene}"] = _preset("redirected", _scene, 100, 1201 + _i)
    PRESETS[f"demo/simple_scene{_scene}"] = _preset("simple", _scene, 10, 2101 + _i)
    PRESETS[f"demo/redirected_scene{_scene}"] = _preset("redirected", _scene, 10, 2201 + _i)
PRESETS["thesis/marking"] = _preset("marking", 0, 100, 1301)
PRESETS["demo/marking"] = _preset("marking", 0, 12, 2301)
# One HALT in a demo, so the cut path is exercised (the thesis scenarios have none: the
# thesis ran 100 complete tasks per scenario).
PRESETS["demo/redirected_scene1_halt"] = _preset(
    "redirected", 1, 10, 2211, referee=((6.0, "HALT"), (7.0, "START")))
# The end-to-end test: three short, simple tasks with exact vision.
PRESETS["e2e/three_tasks"] = _preset(
    "simple", 1, 3, 3001, realism="none", start_distance_bounds_m=(0.4, 2.0),
    table1={**TABLE1, "start_distance_m": (1.0, 0.3, TABLE1["start_distance_m"][2])})


def preset_name_to_scenario_name(preset: str) -> str:
    folder, base = preset.split("/")
    return base if folder == "thesis" else f"{folder}_{base}"


def generate_preset(preset: str) -> str:
    if preset not in PRESETS:
        raise ValueError(f"unknown preset {preset!r}; known: {', '.join(sorted(PRESETS))}")
    params, seed, description = PRESETS[preset]
    gen = generate(params, seed, preset_name_to_scenario_name(preset), description)
    return to_yaml(gen, f"navbench scenarios generate --preset {preset}")


def write_presets(root: Path, names: Optional[Sequence[str]] = None) -> List[Path]:
    written = []
    for preset in names or sorted(PRESETS):
        path = Path(root) / f"{preset}.yaml"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(generate_preset(preset))
        written.append(path)
    return written


# ---- realised statistics --------------------------------------------------------------

def scenario_samples(doc: dict) -> Dict[str, List[float]]:
    """The Table 1 parameters a scenario file fixes, one sample per task or change."""
    samples: Dict[str, List[float]] = {k: [] for k in (
        "start_distance_m", "change_distance_m", "first_change_s", "between_changes_s",
        "num_changes", "completion_at_change")}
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
                    float(change["after_s"]))
                completion = change.get("completion")
                if completion is None:
                    robot_at = current  # unknown: the change distance from the old target
                else:
                    samples["completion_at_change"].append(float(completion))
                    robot_at = [previous[i] + completion * (current[i] - previous[i])
                                for i in range(2)]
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
            rows.append((label, len(arr), float(arr.mean()),
                         float(arr.std(ddof=1)) if len(arr) > 1 else 0.0, mean, std))
        else:
            rows.append((label, 0, None, None, mean, std))
    return rows
