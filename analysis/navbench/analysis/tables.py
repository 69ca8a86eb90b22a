"""Tables 1-4 in the thesis's shape, with statistics: the numeric tables, one column per
statistic (for CSV and JSON). Their display and file forms are table_formats.py."""

from __future__ import annotations

from collections import OrderedDict
from typing import Dict, List, Optional, Sequence

import numpy as np
import pandas as pd

from navbench.analysis import metrics, stats, thesis
from navbench.analysis import plan_status as plan_status_mod

_THESIS_TABLE1 = thesis.data()["table1"]

# thesis Table 1: parameter -> (label, thesis mean, thesis std); the numbers come from the
# thesis's data file (thesis.py), the labels are navbench's
_TABLE1_LABELS = OrderedDict(
    [
        ("total_time_s", "total execution time until Finish (s)"),
        ("change_to_finish_s", "time from Change Target to Finish (s)"),
        ("completion_at_change", "completion rate toward the goal when entering Change Target"),
        ("distance_at_start_m", "distance to goal at Start (m)"),
        ("distance_leaving_change_m", "distance to goal on leaving Change Target (m)"),
        ("time_to_first_change_s", "time to first Change Target (s)"),
        ("time_between_changes_s", "time between Change Targets (s)"),
        ("number_of_changes", "number of Change Targets"),
    ]
)
TABLE1 = OrderedDict(
    (key, (label, _THESIS_TABLE1[key]["mean"], _THESIS_TABLE1[key]["std"]))
    for key, label in _TABLE1_LABELS.items()
)
TABLE2 = [
    ("dispersion", "dispersion"),
    ("avg_speed_mps", "avg speed (m/s)"),
    ("total_time_s", "total time (s)"),
    ("time_over_bound", "time / lower bound"),
]
TABLE3 = [
    ("rmse_position_m", "RMSE position in time (m)"),
    ("rmse_time_s", "RMSE time estimate (s)"),
    # the per-cycle drift of the estimate: the reading on the thesis's scale (docs/metrics.md)
    ("rmse_time_drift_s", "RMSE time-estimate drift per cycle (s)"),
]
PRECISION = {
    "dispersion": 2,
    "avg_speed_mps": 2,
    "total_time_s": 2,
    "time_over_bound": 2,
    "rmse_position_m": 3,
    "rmse_time_s": 3,
    "rmse_time_drift_s": 3,
    "collisions_per_task": 3,
    "crash_speed_mps": 3,
    "invasions_per_task": 3,
    "invasion_depth_m": 5,
}


def strategy_order(names: Sequence[str]) -> List[str]:
    first = {"vg": 0, "tbb": 1, "tbbes": 2}
    return sorted(set(names), key=lambda n: (first.get(n.lower(), 3), n.lower()))


def _baseline_name(names: Sequence[str], baseline: str) -> Optional[str]:
    for name in names:
        if name.lower() == baseline.lower():
            return name
    return None


def _stat_columns(
    prefix: str, values: np.ndarray, base: Optional[np.ndarray], seed: int
) -> Dict[str, float]:
    s = stats.summarise(values, seed=seed)
    p = stats.mann_whitney_p(values, base) if base is not None else None
    return {
        f"{prefix}_mean": s.mean,
        f"{prefix}_std": s.std,
        f"{prefix}_ci_low": s.ci_low,
        f"{prefix}_ci_high": s.ci_high,
        f"{prefix}_n": s.n,
        f"{prefix}_p": float("nan") if p is None else p,
    }


def _grouped(tasks: pd.DataFrame, metric_list, baseline: str, seed: int) -> pd.DataFrame:
    counted = tasks[tasks["counted"]]
    rows = []
    for scenario in sorted(tasks["scenario"].unique()):
        here = counted[counted["scenario"] == scenario]
        everyone = tasks[tasks["scenario"] == scenario]
        names = strategy_order(everyone["strategy"].unique())
        base_name = _baseline_name(names, baseline)
        for strategy in names:
            mine = here[here["strategy"] == strategy]
            all_mine = everyone[everyone["strategy"] == strategy]
            row = {
                "scenario": scenario,
                "strategy": strategy,
                "tasks": len(all_mine),
                "counted": len(mine),
                "halt_cut": int(all_mine["halt_cut"].sum()),
                "not_finished": int(
                    (~all_mine["halt_cut"] & (all_mine["outcome"] != "finish")).sum()
                ),
            }
            for metric, _label in metric_list:
                base = None
                if base_name is not None and strategy != base_name:
                    base = here.loc[here["strategy"] == base_name, metric].to_numpy(float)
                row.update(_stat_columns(metric, mine[metric].to_numpy(float), base, seed))
            rows.append(row)
    return pd.DataFrame(rows)


def table2(tasks: pd.DataFrame, baseline: str = "vg", seed: int = stats.SEED) -> pd.DataFrame:
    """Performance per scenario × strategy: dispersion, average speed, total time, and the
    ratio of the total time to the obstacle-free time-optimal bound."""
    return _grouped(tasks, TABLE2, baseline, seed)


def table3(tasks: pd.DataFrame, baseline: str = "vg", seed: int = stats.SEED) -> pd.DataFrame:
    """Precision per scenario × strategy: per-task RMSE of position in time, of the time
    estimate, and of its per-cycle drift."""
    return _grouped(tasks, TABLE3, baseline, seed)


# Table 4's statistics: (column prefix, task column, whether that column holds a list of
# events per task, pooled over the tasks, rather than one value per task)
SAFETY_COLUMNS = (
    ("collisions_per_task", "collisions", False),
    ("crash_speed_mps", "crash_speeds", True),
    ("invasions_per_task", "invasions", False),
    ("invasion_depth_m", "invasion_depths", True),
)


def _safety_values(tasks: pd.DataFrame, column: str, per_event: bool) -> np.ndarray:
    if per_event:
        return np.array([v for vs in tasks[column] for v in vs], dtype=float)
    return tasks[column].to_numpy(float)


def table4(tasks: pd.DataFrame, baseline: str = "vg", seed: int = stats.SEED) -> pd.DataFrame:
    """Safety per strategy over every scenario: collision and invasion counts, their rates
    per task, mean crash speed and mean invasion depth."""
    counted = tasks[tasks["counted"]]
    names = strategy_order(tasks["strategy"].unique())
    base_name = _baseline_name(names, baseline)
    base = counted[counted["strategy"] == base_name] if base_name else None
    rows = []
    for strategy in names:
        mine = counted[counted["strategy"] == strategy]
        compare = base is not None and strategy != base_name
        row = {
            "strategy": strategy,
            "counted": len(mine),
            "collisions": int(mine["collisions"].sum()),
            "invasions": int(mine["invasions"].sum()),
        }
        for name, column, per_event in SAFETY_COLUMNS:
            row.update(
                _stat_columns(
                    name,
                    _safety_values(mine, column, per_event),
                    _safety_values(base, column, per_event) if compare else None,
                    seed,
                )
            )
        rows.append(row)
    return pd.DataFrame(rows)


def table1(tasks: pd.DataFrame, seed: int = stats.SEED) -> pd.DataFrame:
    """The realised Table 1 over every counted task, next to the thesis's games."""
    counted = tasks[tasks["counted"]]
    pooled: Dict[str, List[float]] = {key: [] for key in TABLE1}
    for _, task in counted.iterrows():
        for key, values in metrics.table1_quantities(task).items():
            pooled[key].extend(values)
    rows = []
    for key, (label, thesis_mean, thesis_std) in TABLE1.items():
        s = stats.summarise(np.array(pooled[key], dtype=float), seed=seed)
        rows.append(
            {
                "parameter": key,
                "label": label,
                "n": s.n,
                "mean": s.mean,
                "std": s.std,
                "ci_low": s.ci_low,
                "ci_high": s.ci_high,
                "thesis_mean": thesis_mean,
                "thesis_std": thesis_std,
                "ratio": s.mean / thesis_mean if s.n else float("nan"),
            }
        )
    return pd.DataFrame(rows)


def planning_table(planning_us: Dict[str, np.ndarray]) -> pd.DataFrame:
    """Planning time per strategy over every telemetry cycle, ms."""
    rows = [
        {"strategy": name, **metrics.planning_summary(planning_us[name])}
        for name in strategy_order(planning_us)
    ]
    return pd.DataFrame(
        rows, columns=["strategy", "cycles", "mean_ms", "std_ms", "median_ms", "p95_ms", "max_ms"]
    )


def plan_status_table(plan_status: Dict[str, np.ndarray]) -> pd.DataFrame:
    """Planning cycles per plan status (ok, no_path, start_blocked, goal_moved, timed_out,
    and unrecorded for logs from before the field) per strategy."""
    return plan_status_mod.table(plan_status, strategy_order(plan_status))


def build_all(
    tasks: pd.DataFrame,
    planning_us: Dict[str, np.ndarray],
    baseline: str = "vg",
    seed: int = stats.SEED,
    plan_status: Optional[Dict[str, np.ndarray]] = None,
    planner_fault: Optional[Dict[str, np.ndarray]] = None,
) -> "OrderedDict[str, pd.DataFrame]":
    """Every table; the plan status table when `plan_status` is given, the planner faults
    per strategy when `planner_fault` is (faults.py)."""
    built = OrderedDict(
        [
            ("table1", table1(tasks, seed)),
            ("table2", table2(tasks, baseline, seed)),
            ("table3", table3(tasks, baseline, seed)),
            ("table4", table4(tasks, baseline, seed)),
            ("planning", planning_table(planning_us)),
        ]
    )
    if plan_status is not None:
        built["plan_status"] = plan_status_table(plan_status)
    if planner_fault is not None:
        from navbench.analysis import faults

        built["planner_faults"] = faults.table(planner_fault, strategy_order(planner_fault))
    return built
