"""compare-thesis: every cell of Tables 2-4 beside the thesis's, the verdict on each claim,
and the forest plot of the effects (docs/metrics.md, "Comparing with the thesis")."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Optional

import numpy as np
import pandas as pd

from navbench.analysis import claims, effects, stats, thesis

TABLE2_METRICS = ("dispersion", "avg_speed_mps", "total_time_s")
# the forest plot's panels, the headline first
FOREST_METRICS = ("total_time_s", "avg_speed_mps", "dispersion")


@dataclass
class Comparison:
    cells: Dict[str, pd.DataFrame]  # table2, table3, table4
    verdicts: List[Dict]
    time_column: str


def _cell(values, thesis_mean, thesis_std, seed) -> Dict:
    s = stats.summarise(np.asarray(values, dtype=float), seed=seed)
    return {
        "thesis_mean": thesis_mean,
        "thesis_std": thesis_std,
        "navbench_mean": s.mean,
        "navbench_ci_low": s.ci_low,
        "navbench_ci_high": s.ci_high,
        "navbench_n": s.n,
        "ratio": s.mean / thesis_mean if thesis_mean else float("nan"),
    }


def _table_cells(tasks, d, table, metrics, strategies, seed, columns=None) -> pd.DataFrame:
    rows = []
    for key in thesis.scenarios(d):
        here = tasks[tasks["thesis_scenario"] == key]
        for strategy in strategies:
            mine = here[here["strategy"] == strategy]
            for metric in metrics:
                column = (columns or {}).get(metric, metric)
                mean, std = d[table][key][strategy][metric]
                values = mine[column].to_numpy(float) if column in mine else []
                rows.append(
                    {
                        "scenario": key,
                        "strategy": strategy,
                        "metric": metric,
                        "navbench_column": column,
                        **_cell(values, mean, std, seed),
                    }
                )
    return pd.DataFrame(rows)


def _table4_cells(tasks: pd.DataFrame, d: Dict, seed: int) -> pd.DataFrame:
    """Counts as rates per 100 tasks (the thesis's totals are over 700 tasks a strategy)."""
    thesis_tasks = 7 * d["tasks_per_scenario"]
    rows = []
    for strategy in thesis.STRATEGIES:
        mine = tasks[tasks["strategy"] == strategy]
        t4 = d["table4"][strategy]
        for metric, column, per_event, thesis_value in (
            ("collisions_per_100", "collisions", False, 100 * t4["collisions"] / thesis_tasks),
            ("mean_collision_speed_mps", "crash_speeds", True, t4["mean_collision_speed_mps"]),
            ("invasions_per_100", "invasions", False, 100 * t4["invasions"] / thesis_tasks),
            ("mean_invasion_depth_m", "invasion_depths", True, t4["mean_invasion_depth_m"]),
        ):
            if per_event:
                values = np.array([v for vs in mine[column] for v in vs], dtype=float)
            else:
                values = 100.0 * mine[column].to_numpy(float)
            cell = _cell(values, thesis_value, None, seed)
            if thesis_value is None:
                cell["ratio"] = float("nan")
            rows.append({"strategy": strategy, "metric": metric, **cell})
    return pd.DataFrame(rows)


def compare(
    tasks: pd.DataFrame,
    time_reading: str = thesis.DEFAULT_TIME_READING,
    seed: int = stats.SEED,
    d: Optional[Dict] = None,
) -> Comparison:
    """Cells and verdicts of `tasks` (a pipeline task table) against the thesis."""
    d = d if d is not None else thesis.data()
    time_column = thesis.TIME_READINGS[time_reading]
    tagged = tasks.assign(thesis_scenario=tasks["scenario"].map(claims.thesis_scenario))
    counted = tagged[tagged["counted"]]
    cells = {
        "table2": _table_cells(counted, d, "table2", TABLE2_METRICS, thesis.STRATEGIES, seed),
        "table3": _table_cells(
            counted,
            d,
            "table3",
            ("rmse_position_m", "rmse_time_s"),
            ("tbb", "tbbes"),
            seed,
            columns={"rmse_time_s": time_column},
        ),
        "table4": _table4_cells(counted, d, seed),
    }
    verdicts = claims.evaluate(thesis.claims_from(d, time_column), tasks, seed)
    return Comparison(cells, verdicts, time_column)


def _fmt(value, digits=3) -> str:
    if value is None or (isinstance(value, float) and not np.isfinite(value)):
        return "–"
    return f"{value:.{digits}g}"


def _cells_markdown(frame: pd.DataFrame, keys: List[str]) -> str:
    lines = [
        "| " + " | ".join([*keys, "thesis", "navbench [95 % CI] (n)", "navbench / thesis"]) + " |",
        "|" + "---|" * (len(keys) + 3),
    ]
    for _, r in frame.iterrows():
        thesis_text = _fmt(r["thesis_mean"])
        if r.get("thesis_std") is not None and np.isfinite(r.get("thesis_std") or np.nan):
            thesis_text += f" ± {_fmt(r['thesis_std'])}"
        ours = (
            f"{_fmt(r['navbench_mean'])} [{_fmt(r['navbench_ci_low'])}, "
            f"{_fmt(r['navbench_ci_high'])}] ({r['navbench_n']})"
        )
        cells = [str(r[k]) for k in keys] + [thesis_text, ours, _fmt(r["ratio"], 2)]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _verdict_line(row: Dict) -> str:
    ours = _fmt(row.get("navbench"))
    if row.get("ci"):
        ours += f" [{_fmt(row['ci'][0])}, {_fmt(row['ci'][1])}]"
    if row.get("p") is not None:
        ours += f", p = {row['p']:.2g}"
    if row.get("detail"):
        ours = row["detail"]
    band = f", band {row['band'][0]}–{row['band'][1]}" if row.get("band") else ""
    return (
        f"- **{row['verdict']}**: `{row['claim']}` {row['text']} ({row['effect']} "
        f"{row['compare']}; thesis {_fmt(row['thesis'])}{band}; navbench {ours})"
    )


def verdict_markdown(comparison: Comparison) -> str:
    counts = claims.summary(comparison.verdicts)
    head = ", ".join(f"{n} {name}" for name, n in counts.items())
    lines = [f"## Verdicts ({head})", ""]
    lines += [_verdict_line(row) for row in comparison.verdicts]
    return "\n".join(lines)


def markdown(comparison: Comparison) -> str:
    c = comparison.cells
    return "\n\n".join(
        [
            "## Table 2 (performance), navbench against the thesis",
            _cells_markdown(c["table2"], ["scenario", "strategy", "metric"]),
            f"## Table 3 (precision); time column: `{comparison.time_column}`",
            _cells_markdown(c["table3"], ["scenario", "strategy", "metric"]),
            "## Table 4 (safety, all scenarios; counts per 100 tasks)",
            _cells_markdown(c["table4"], ["strategy", "metric"]),
            verdict_markdown(comparison),
        ]
    )


def to_json(comparison: Comparison) -> str:
    """One JSON object per claim, one a line."""
    return "\n".join(
        json.dumps(row, allow_nan=False, default=_plain) for row in comparison.verdicts
    )


def _plain(value):
    if isinstance(value, (np.integer, np.floating)):
        return value.item()
    raise TypeError(type(value))


def forest(tasks: pd.DataFrame, d: Dict, metric: str, seed: int = stats.SEED) -> pd.DataFrame:
    """TBB/VG and TBBES/VG mean ratios of `metric` per scenario, CIs, the thesis's ratio."""
    tagged = tasks[tasks["counted"]].assign(
        thesis_scenario=tasks["scenario"].map(claims.thesis_scenario)
    )
    rows = []
    for key in thesis.scenarios(d):
        here = tagged[tagged["thesis_scenario"] == key]
        base = here.loc[here["strategy"] == "vg", metric].to_numpy(float)
        for strategy in ("tbb", "tbbes"):
            mine = here.loc[here["strategy"] == strategy, metric].to_numpy(float)
            e = effects.ratio([base], [mine], seed=seed)
            rows.append(
                {
                    "scenario": key,
                    "strategy": strategy,
                    "ratio": e.value,
                    "ci_low": e.ci_low,
                    "ci_high": e.ci_high,
                    "thesis": thesis.table_ratio(d, "table2", metric, "vg", strategy, [key]),
                }
            )
    return pd.DataFrame(rows)


def write(comparison: Comparison, tasks: pd.DataFrame, out: Path, seed: int) -> List[Path]:
    """verdicts.jsonl, the cell tables as CSV, comparison.md and the forest plot."""
    from navbench.analysis import thesis_plot

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = [out / "verdicts.jsonl", out / "comparison.md"]
    written[0].write_text(to_json(comparison) + "\n")
    written[1].write_text(markdown(comparison) + "\n")
    for name, frame in comparison.cells.items():
        path = out / f"thesis_{name}.csv"
        frame.to_csv(path, index=False)
        written.append(path)
    frames = {m: forest(tasks, thesis.data(), m, seed) for m in FOREST_METRICS}
    written += thesis_plot.write_forest(frames, out / "forest")
    return written
