"""What a generated scenario is: the thesis's Table 1, the generator's parameters and the
generated content (scenarios/README.md; generate.py draws it, files.py writes it)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

from navbench.scenarios.robot import RobotModel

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
    # robot_limits of the file, and the generator's robot (robot.py) that uses them
    vmax_mps: float = 3.0
    accel_mps2: float = 3.0
    brake_mps2: float = 3.0
    frame_s: float = 1.0 / 60.0  # the coach plays changes on the simulator's frames
    # the loop's latency: actuation 0.030 + vision 0.035 + one planning frame, s
    response_s: float = 0.08
    # from the generator's robot meeting the Finish rule to the coach ending the task, s:
    # vision (0.035 s) and the coach's frame (0.017 s), plus the 0.10 s by which VG and
    # TBBES (medians 0.117 s and 0.083 s) Finished later than this robot with 0.05 s on
    # thesis/redirected_scene1 (scenarios/README.md, "What a run realises")
    finish_latency_s: float = 0.15
    # the factor on two timing rows of Table 1 (the count of changes and the gap between
    # them); None: the balanced factor of conflicts.py, which leaves them and the total
    # time equally far from the table (scenarios/README.md); 1.0: the table's means
    timing_scale: Optional[float] = None
    # a new target's direction from the robot: normal with this spread (rad) around the
    # robot's direction of motion; None: uniform (scenarios/README.md, "Completion")
    heading_spread_rad: Optional[float] = None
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

    def resolved_timing_scale(self) -> float:
        """timing_scale, or the balanced factor of conflicts.py when it is None."""
        if self.timing_scale is not None:
            return float(self.timing_scale)
        from navbench.scenarios.conflicts import balanced_timing_scale

        return balanced_timing_scale(self.table1 or TABLE1)

    def robot_model(self) -> RobotModel:
        return RobotModel(
            self.vmax_mps,
            self.accel_mps2,
            self.brake_mps2,
            self.frame_s,
            self.response_s,
            finish_latency_s=self.finish_latency_s,
        )


class GenerationError(RuntimeError):
    """The parameters leave no feasible point (e.g. a margin larger than the field)."""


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
