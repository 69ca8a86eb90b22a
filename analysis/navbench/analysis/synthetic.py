"""Synthetic logs, for the tests and ``navbench bench analysis``.

The synthetic run is written with the real nbmsg types through lcm.EventLog, exactly as
a recorder would store them: SIM_TRUTH and REFEREE every 1/60 s frame, one NAV_TELEMETRY
batch per frame while a task runs (its robot with a sampled trajectory and the obstacles a
planner would report: the other robots and the field's twelve boxes), TASK_EVENT from the
"coach" and a few GAME_EVENT fouls. The robot moves on a straight line with a trapezoidal
speed profile; the planned path wobbles a little each cycle so the dispersion is realistic
(> 1).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Dict, Iterable, Optional, Sequence, Tuple

import numpy as np

from navbench.analysis import messages

nb = messages.nbmsg
FRAME_US = 16667


def telemetry_msg(
    utime: int,
    task_id: int,
    state: int,
    strategy: str,
    samples: Iterable[Sequence[float]],
    team: int = 0,
    robot_id: int = 0,
    estimated_time_s: float = 0.0,
    goal: Tuple[float, float] = (0.0, 0.0),
    planning_time_us: int = 1000,
    position: Tuple[float, float] = (0.0, 0.0),
    plan_status: int = 0,
    obstacles: Iterable[Sequence[float]] = (),
):
    """One robot's nav_telemetry_t; `obstacles`: (kind, x, y, max_x, max_y, vx, vy, radius)."""
    m = nb.nav_telemetry_t()
    m.utime, m.vision_frame, m.team, m.robot_id = utime, utime // FRAME_US, team, robot_id
    m.task_id, m.state, m.strategy, m.plan_status = task_id, state, strategy, plan_status
    m.goal_x, m.goal_y = goal
    m.estimated_time_to_goal = estimated_time_s
    m.vision_x, m.vision_y = position
    m.filtered_x, m.filtered_y = position
    m.planning_time_us = planning_time_us
    out = []
    for t, x, y, vx, vy in samples:
        s = nb.trajectory_sample_t()
        s.t, s.x, s.y, s.vx, s.vy = t, x, y, vx, vy
        out.append(s)
    m.samples, m.num_samples = out, len(out)
    m.obstacles = []
    for kind, x, y, max_x, max_y, vx, vy, radius in obstacles:
        o = nb.nav_obstacle_t()
        o.kind, o.x, o.y, o.max_x, o.max_y = kind, x, y, max_x, max_y
        o.vx, o.vy, o.radius = vx, vy, radius
        m.obstacles.append(o)
    m.num_obstacles = len(m.obstacles)
    return m


def batch_msg(robots: Sequence, utime: Optional[int] = None, team: Optional[int] = None):
    """A NAV_TELEMETRY batch of `robots` (nav_telemetry_t); its time, frame and team are the
    first robot's unless given."""
    m = nb.nav_telemetry_batch_t()
    first = robots[0] if robots else None
    m.utime = utime if utime is not None else (first.utime if first else 0)
    m.vision_frame = first.vision_frame if first else m.utime // FRAME_US
    m.team = team if team is not None else (first.team if first else 0)
    m.robots, m.num_robots = list(robots), len(robots)
    return m


# The field's boxes as a planner reports them (nav_obstacle_t.KIND_RECTANGLE: min and max
# corners, the corner radius = a 0.09 m robot radius): two defense areas, four boundary
# walls, and the side and back walls of both goals.
FIELD_BOXES = [
    (3, x0, y0, x1, y1, 0.0, 0.0, 0.09)
    for x0, y0, x1, y1 in (
        (-5.2, -1.0, -4.0, 1.0),
        (4.0, -1.0, 5.2, 1.0),
        (5.2, -3.7, 5.4, 3.7),
        (-5.4, -3.7, -5.2, 3.7),
        (-5.4, 3.5, 5.4, 3.7),
        (-5.4, -3.7, 5.4, -3.5),
        (4.68, -0.52, 5.2, 0.52),
        (4.5, 0.5, 4.68, 0.52),
        (4.5, -0.52, 4.68, -0.5),
        (-5.2, -0.52, -4.68, 0.52),
        (-4.68, 0.5, -4.5, 0.52),
        (-4.68, -0.52, -4.5, -0.5),
    )
]


def truth_msg(utime: int, robots: Iterable[Tuple[int, int, float, float, float, float]]):
    """robots: (team, id, x, y, vx, vy)."""
    m = nb.sim_truth_t()
    m.utime, m.frame_number = utime, utime // FRAME_US
    out = []
    for team, rid, x, y, vx, vy in robots:
        r = nb.robot_state_t()
        r.team, r.id, r.x, r.y, r.vx, r.vy = team, rid, x, y, vx, vy
        out.append(r)
    m.robots, m.num_robots = out, len(out)
    return m


def task_event_msg(
    utime: int,
    task_id: int,
    event: int,
    robot: Tuple[float, float],
    target: Tuple[float, float],
    scenario: str = "synthetic",
    team: int = 0,
    robot_id: int = 0,
    measured: bool = True,
    target_index: int = 0,
    detail: str = "",
):
    m = nb.task_event_t()
    m.utime, m.task_id, m.event, m.team, m.robot_id = utime, task_id, event, team, robot_id
    m.measured, m.target_index = measured, target_index
    m.robot_x, m.robot_y = robot
    m.target_x, m.target_y = target
    m.scenario, m.detail = scenario, detail
    return m


def game_event_msg(
    utime: int,
    kind: int,
    violator: Tuple[int, int],
    victim: Tuple[int, int] = (0, -1),
    crash_speed: float = 0.0,
    invasion_depth: float = 0.0,
):
    m = nb.game_event_t()
    m.utime, m.type = utime, kind
    m.by_team = violator[0]
    m.violator_team, m.violator_id = violator
    m.victim_team, m.victim_id = victim
    m.crash_speed, m.invasion_depth = crash_speed, invasion_depth
    return m


def referee_msg(utime: int, game_state: int = 2):
    m = nb.referee_state_t()
    m.utime, m.game_state = utime, game_state
    return m


class LogWriter:
    """Writes messages in order; receive time = sim time (as a lockstep run records it)."""

    def __init__(self, path: Path):
        import lcm

        self.path = Path(path)
        self._log = lcm.EventLog(str(path), "w", overwrite=True)

    def write(self, utime: int, channel: str, msg) -> None:
        self._log.write_event(utime, channel, msg.encode())

    def close(self) -> None:
        self._log.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _profile(distance_m: float, vmax: float = 2.0, acc: float = 3.0):
    """Trapezoid (or triangle) speed profile: (duration, position-at-time function)."""
    t_acc = vmax / acc
    if acc * t_acc**2 >= distance_m:
        t_acc = (distance_m / acc) ** 0.5
        vmax = acc * t_acc
    cruise = max(0.0, (distance_m - acc * t_acc**2) / vmax)
    total = 2 * t_acc + cruise

    def s_at(t):
        t = np.clip(t, 0.0, total)
        a = np.minimum(t, t_acc)
        s = 0.5 * acc * a**2
        c = np.clip(t - t_acc, 0.0, cruise)
        s = s + vmax * c
        d = np.clip(t - t_acc - cruise, 0.0, t_acc)
        return s + vmax * d - 0.5 * acc * d**2

    return total, s_at


@dataclass
class _Plan:
    """One synthetic task's straight line and its trapezoidal speed profile."""

    position: np.ndarray
    target: np.ndarray
    direction: np.ndarray
    duration: float
    s_at: object  # distance along the line at time t, m


def _write_frame(
    log,
    utime: int,
    k: int,
    frames: int,
    task: int,
    plan: _Plan,
    others,
    rng,
    strategy: str,
    samples_per_plan: int,
    wobble_m: float,
) -> None:
    """SIM_TRUTH, REFEREE and NAV_TELEMETRY of frame k of a task."""
    S = nb.nav_telemetry_t
    t = k * FRAME_US * 1e-6
    here = plan.position + plan.direction * plan.s_at(t)
    speed = (plan.s_at(t + 1e-3) - plan.s_at(t)) / 1e-3
    robots = [(0, 0, here[0], here[1], *(plan.direction * speed))]
    robots += [(team, rid, x, y, 0.0, 0.0) for team, rid, x, y in others]
    log.write(utime, "SIM_TRUTH", truth_msg(utime, robots))
    log.write(utime, "REFEREE", referee_msg(utime))
    ts = np.linspace(0.0, max(plan.duration - t, 0.0), samples_per_plan)
    along = plan.s_at(t + ts)[:, None] * plan.direction + plan.position
    side = np.array([-plan.direction[1], plan.direction[0]])
    bend = np.sin(np.linspace(0, np.pi, samples_per_plan))[:, None] * side
    along = along + bend * rng.normal(0.0, wobble_m)
    samples = np.column_stack([ts, along, np.zeros((samples_per_plan, 2))])
    state = (
        S.STATE_START if k == 0 else (S.STATE_FINISH if k == frames - 1 else S.STATE_PATH_EXECUTION)
    )
    obstacles = [(1, x, y, x, y, 0.0, 0.0, 0.18) for _team, _rid, x, y in others] + FIELD_BOXES
    telemetry = telemetry_msg(
        utime,
        task,
        state,
        strategy,
        samples,
        estimated_time_s=plan.duration - t,
        goal=tuple(plan.target),
        planning_time_us=int(rng.gamma(4.0, 400.0)),
        position=tuple(here),
        obstacles=obstacles,
    )
    log.write(utime, "NAV_TELEMETRY", batch_msg([telemetry]))


@dataclass
class _Run:
    """What every task of a synthetic run shares."""

    log: object
    rng: object
    others: list
    strategy: str
    scenario: str
    samples_per_plan: int
    wobble_m: float


def _write_task(run: _Run, task: int, utime: int, plan: _Plan) -> Tuple[int, int]:
    """Start, frames, maybe an invasion, Finish; (the next utime, the events written)."""
    E = nb.task_event_t
    start, target = tuple(plan.position), tuple(plan.target)
    run.log.write(
        utime, "TASK_EVENT", task_event_msg(utime, task, E.EVENT_START, start, target, run.scenario)
    )
    frames = int(np.ceil(plan.duration * 1e6 / FRAME_US)) + 1
    end_u = utime + (frames - 1) * FRAME_US
    for k in range(frames):
        _write_frame(
            run.log,
            utime,
            k,
            frames,
            task,
            plan,
            run.others,
            run.rng,
            run.strategy,
            run.samples_per_plan,
            run.wobble_m,
        )
        utime += FRAME_US
    events = 2 + 3 * frames
    if task % 10 == 3:
        invasion = nb.game_event_t.DEFENSE_AREA_INVASION
        run.log.write(
            end_u, "GAME_EVENT", game_event_msg(end_u, invasion, (0, 0), invasion_depth=0.01)
        )
        events += 1
    run.log.write(
        end_u,
        "TASK_EVENT",
        task_event_msg(end_u, task, E.EVENT_FINISH, target, target, run.scenario),
    )
    return utime, events


def write_synthetic_run(
    path: Path,
    tasks: int = 100,
    strategy: str = "tbbes",
    scenario: str = "synthetic",
    seed: int = 1,
    obstacles: int = 11,
    samples_per_plan: int = 30,
    wobble_m: float = 0.01,
) -> Dict:
    """A run of `tasks` straight-line navigation tasks of robot blue 0; returns a summary."""
    rng = np.random.default_rng(seed)
    others = [
        (1, k, float(rng.uniform(-4, 4)), float(rng.uniform(-2.5, 2.5))) for k in range(obstacles)
    ]
    utime = 0
    position = np.array([0.0, 0.0])
    events = 0
    with LogWriter(path) as log:
        run = _Run(log, rng, others, strategy, scenario, samples_per_plan, wobble_m)
        for task in range(tasks):
            target = np.array([rng.uniform(-4, 4), rng.uniform(-2.5, 2.5)])
            delta = target - position
            distance = float(np.hypot(*delta))
            direction = delta / distance if distance > 0 else np.array([1.0, 0.0])
            utime, written = _write_task(
                run, task, utime, _Plan(position, target, direction, *_profile(distance))
            )
            events += written
            position = target
    return {"path": str(path), "events": events, "bytes": Path(path).stat().st_size, "tasks": tasks}
