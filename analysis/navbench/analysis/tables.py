"""Tables 1-4 in the thesis's shape, with statistics, and their CSV / Markdown / LaTeX /
JSON forms. Each table exists twice: numeric (one column per statistic, for CSV and JSON)
and display (one text cell per metric, "mean ± std [CI] p", for Markdown and LaTeX)."""

from __future__ import annotations

import json
import math
from collections import OrderedDict
from pathlib import Path
from typing import Dict, List, Optional, Sequence

import numpy as np
import pandas as pd

from navbench.analysis import metrics, stats
from navbench.analysis import plan_status as plan_status_mod

# thesis Table 1 (mission.md): parameter -> (label, thesis mean, thesis std)
TABLE1 = OrderedDict(
    [
        ("total_time_s", ("total execution time until Finish (s)", 3.95, 4.05)),
        ("change_to_finish_s", ("time from Change Target to Finish (s)", 0.35, 0.43)),
        (
            "completion_at_change",
            ("completion rate toward the goal when entering Change Target", 0.89, 0.13),
        ),
        ("distance_at_start_m", ("distance to goal at Start (m)", 0.75, 1.25)),
        (
            "distance_leaving_change_m",
            ("distance to goal on leaving Change Target (m)", 1.47, 1.43),
        ),
        ("time_to_first_change_s", ("time to first Change Target (s)", 0.06, 0.12)),
        ("time_between_changes_s", ("time between Change Targets (s)", 0.10, 0.17)),
        ("number_of_changes", ("number of Change Targets", 24, 28)),
    ]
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
]
PRECISION = {
    "dispersion": 2,
    "avg_speed_mps": 2,
    "total_time_s": 2,
    "time_over_bound": 2,
    "rmse_position_m": 3,
    "rmse_time_s": 3,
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
    """Precision per scenario × strategy: per-task RMSE of position in time and of the time
    estimate."""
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
) -> "OrderedDict[str, pd.DataFrame]":
    """Every table; the plan status table when `plan_status` is given."""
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
    return built


# ---- display ---------------------------------------------------------------------------


def _num(value, digits: int) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "n/a"
    return f"{value:.{digits}f}"


def cell(row: pd.Series, prefix: str, digits: int) -> str:
    """ "mean ± std [ci_low, ci_high]" plus " p=…" when a test was made."""
    if row[f"{prefix}_n"] == 0:
        return "n/a"
    text = (
        f"{_num(row[f'{prefix}_mean'], digits)} ± {_num(row[f'{prefix}_std'], digits)} "
        f"[{_num(row[f'{prefix}_ci_low'], digits)}, {_num(row[f'{prefix}_ci_high'], digits)}]"
    )
    p = row.get(f"{prefix}_p")
    if p is not None and math.isfinite(p):
        text += f" p={p:.2g}"
    return text


def display(name: str, table: pd.DataFrame) -> pd.DataFrame:
    """The text form of a numeric table, as the thesis prints it."""
    if name in ("table2", "table3"):
        metric_list = TABLE2 if name == "table2" else TABLE3
        out = table[["scenario", "strategy", "counted"]].copy()
        out.columns = ["test case", "strategy", "n"]
        for metric, label in metric_list:
            out[label] = [cell(r, metric, PRECISION[metric]) for _, r in table.iterrows()]
        return out
    if name == "table4":
        out = pd.DataFrame(
            {
                "strategy": table["strategy"],
                "n": table["counted"],
                "collisions": table["collisions"],
            }
        )
        out["collisions per task"] = [
            cell(r, "collisions_per_task", 3) for _, r in table.iterrows()
        ]
        out["mean collision speed (m/s)"] = [
            cell(r, "crash_speed_mps", 3) for _, r in table.iterrows()
        ]
        out["invasions"] = table["invasions"]
        out["invasions per task"] = [cell(r, "invasions_per_task", 3) for _, r in table.iterrows()]
        out["mean invasion depth (m)"] = [
            cell(r, "invasion_depth_m", 5) for _, r in table.iterrows()
        ]
        return out
    if name == "table1":
        return pd.DataFrame(
            {
                "parameter": table["label"],
                "n": table["n"],
                "mean ± std [95% CI]": [
                    f"{_num(r['mean'], 3)} ± {_num(r['std'], 3)} "
                    f"[{_num(r['ci_low'], 3)}, {_num(r['ci_high'], 3)}]"
                    if r["n"]
                    else "n/a"
                    for _, r in table.iterrows()
                ],
                "thesis mean ± std": [
                    f"{r['thesis_mean']:g} ± {r['thesis_std']:g}" for _, r in table.iterrows()
                ],
            }
        )
    if name == "plan_status":
        return table.copy()
    out = table.copy()
    for column in out.columns[2:]:
        out[column] = [_num(v, 3) for v in out[column]]
    return out


TITLES = {
    "table1": "Table 1: navigation statistics (realised)",
    "table2": "Table 2: performance",
    "table3": "Table 3: precision",
    "table4": "Table 4: safety over all tests",
    "planning": "Planning time per strategy (ms)",
    "plan_status": "Plan status per strategy (planning cycles)",
}


def to_markdown(table: pd.DataFrame) -> str:
    header = [str(c) for c in table.columns]
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    for row in table.itertuples(index=False):
        lines.append("| " + " | ".join(str(v).replace("|", "\\|") for v in row) + " |")
    return "\n".join(lines) + "\n"


_TEX = {
    "\\": r"\textbackslash{}",
    "&": r"\&",
    "%": r"\%",
    "$": r"\$",
    "#": r"\#",
    "_": r"\_",
    "{": r"\{",
    "}": r"\}",
    "~": r"\textasciitilde{}",
    "^": r"\^{}",
    "±": r"$\pm$",
}


def _tex(text) -> str:
    return "".join(_TEX.get(ch, ch) for ch in str(text))


def to_latex(table: pd.DataFrame, caption: str) -> str:
    lines = [
        r"\begin{table}[ht]",
        r"\centering",
        r"\caption{" + _tex(caption) + "}",
        r"\begin{tabular}{" + "l" * len(table.columns) + "}",
        r"\hline",
        " & ".join(_tex(c) for c in table.columns) + r" \\",
        r"\hline",
    ]
    for row in table.itertuples(index=False):
        lines.append(" & ".join(_tex(v) for v in row) + r" \\")
    lines += [r"\hline", r"\end{tabular}", r"\end{table}"]
    return "\n".join(lines) + "\n"


def _jsonable(value):
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.floating, float)):
        return float(value) if math.isfinite(value) else None
    return value


def to_json(tables: Dict[str, pd.DataFrame], extra: Optional[Dict] = None) -> str:
    out = {
        name: [{k: _jsonable(v) for k, v in row.items()} for row in table.to_dict(orient="records")]
        for name, table in tables.items()
    }
    out.update(extra or {})
    return json.dumps(out)


def write(tables: Dict[str, pd.DataFrame], out_dir: Path) -> List[Path]:
    """NAME.csv (numeric), NAME.md and NAME.tex (display) for every table."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for name, table in tables.items():
        shown = display(name, table)
        paths = {
            out_dir / f"{name}.csv": table.to_csv(index=False),
            out_dir / f"{name}.md": f"## {TITLES[name]}\n\n" + to_markdown(shown),
            out_dir / f"{name}.tex": to_latex(shown, TITLES[name]),
        }
        for path, text in paths.items():
            path.write_text(text)
            written.append(path)
    return written


def task_csv(tasks: pd.DataFrame) -> str:
    """Per-task rows (list columns as JSON) for notebooks and spreadsheets."""
    out = tasks.drop(columns=["telemetry_rows"], errors="ignore").copy()
    for column in out.columns:
        if out[column].map(lambda v: isinstance(v, list)).any():
            out[column] = out[column].map(json.dumps)
    return out.to_csv(index=False)
