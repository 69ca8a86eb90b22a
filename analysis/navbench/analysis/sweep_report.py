"""The outputs of ``navbench sweep``: a tidy CSV (one row per task and setting, with the
swept values), a summary per (scenario, strategy, setting) with 95 % bootstrap CIs, and
the figures of each strategy's mean time and its ratio to VG against the first swept
parameter.

The ratio to VG is paired: a strategy's task and VG's same task (same scenario, seed,
robot, task id and setting) both counted; the ratio of the mean times, with a bootstrap
that resamples the pairs. "all" pools the scenarios.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Dict, List, Sequence

import numpy as np
import pandas as pd

from navbench.analysis import stats

BASELINE = "vg"
ALL = "all"
# a task's identity: its own scenario (not "all"), seed, robot and task id
PAIR_KEYS = ["task_scenario", "seed", "team", "robot_id", "task_id"]
TIME = "total_time_s"


def tidy(planned, tasks: pd.DataFrame) -> pd.DataFrame:
    """One row per task and setting: the task's row of the analysis, with `variant` (its
    run's setting) and one column per swept key. A strategy that a key does not reach
    shares its run between that key's values, so its tasks appear once per value."""
    sweep = planned.sweep
    by_run = {name: part for name, part in tasks.groupby("run", sort=False)}
    rows = []
    for (index, _strategy, _stem, seed), key in planned.runs.items():
        part = by_run.get(key)
        if part is None:
            continue  # the run failed; the sweep reported it
        point = sweep.points()[index]
        part = part.drop(columns=["telemetry_rows"], errors="ignore").copy()
        part.insert(0, "seed", seed)
        part.insert(0, "variant", key.split("/")[1].partition("@")[2])
        for name in reversed(sweep.keys):
            part.insert(0, name, _number(point[name]))
        rows.append(part)
    return pd.concat(rows, ignore_index=True) if rows else pd.DataFrame()


def _number(value: str):
    try:
        return float(value)
    except ValueError:
        return value


def _ratio_ci(values: np.ndarray, base: np.ndarray) -> tuple:
    if len(values) < 2:
        return float("nan"), float("nan")
    rng = np.random.default_rng(stats.SEED)
    picks = rng.integers(0, len(values), size=(stats.BOOTSTRAP_RESAMPLES, len(values)))
    ratios = values[picks].mean(axis=1) / base[picks].mean(axis=1)
    tail = (1.0 - stats.CONFIDENCE) / 2.0
    low, high = np.quantile(ratios, [tail, 1.0 - tail])
    return float(low), float(high)


def summary(rows: pd.DataFrame, keys: Sequence[str], baseline: str = BASELINE) -> pd.DataFrame:
    """Per (scenario or "all", strategy, setting): its tasks, the counted ones, the mean
    time and its CI, and the paired ratio to `baseline` (ratio_to_vg for VG) with its CI."""
    counted = rows[rows["counted"].astype(bool)].assign(task_scenario=lambda t: t["scenario"])
    pooled = pd.concat([counted, counted.assign(scenario=ALL)], ignore_index=True)
    group = ["scenario", "strategy", *keys]
    base = pooled[pooled["strategy"] == baseline][["scenario", *PAIR_KEYS, *keys, TIME]]
    out = []
    # every task of the group, counted or not (a timed-out task is not counted)
    everything = pd.concat([rows, rows.assign(scenario=ALL)], ignore_index=True)
    n_tasks = everything.groupby(group, sort=False).size()
    for name, part in pooled.groupby(group, sort=False):
        s = stats.summarise(part[TIME].to_numpy())
        row = dict(zip(group, name))
        row.update(n_tasks=int(n_tasks[name]), n=s.n, time_mean_s=s.mean)
        row.update(time_ci_low_s=s.ci_low, time_ci_high_s=s.ci_high)
        paired = part.merge(base, on=["scenario", *PAIR_KEYS, *keys], suffixes=("", "_b"))
        paired = paired[np.isfinite(paired[TIME]) & np.isfinite(paired[f"{TIME}_b"])]
        if len(paired) and row["strategy"] != baseline:
            values, other = paired[TIME].to_numpy(), paired[f"{TIME}_b"].to_numpy()
            low, high = _ratio_ci(values, other)
            row.update(
                n_paired=len(paired),
                **{f"ratio_to_{baseline}": float(values.mean() / other.mean())},
                ratio_ci_low=low,
                ratio_ci_high=high,
            )
        out.append(row)
    return pd.DataFrame(out)


def _x_positions(values: Sequence) -> tuple:
    """Numeric values as they are; anything else as evenly spaced categories."""
    if all(isinstance(v, float) for v in values):
        return list(values), None
    return list(range(len(values))), [str(v) for v in values]


def _lines(table: pd.DataFrame, keys: Sequence[str]):
    """(label, part) per strategy, and per value of the second key if there is one."""
    by = ["strategy", *keys[1:2]]
    for name, part in table.groupby(by, sort=False):
        name = name if isinstance(name, tuple) else (name,)
        label = name[0] if len(name) == 1 else f"{name[0]}, {keys[1]}={name[1]}"
        yield label, part.sort_values(keys[0])


def figure(table: pd.DataFrame, keys: Sequence[str], what: str, path: Path) -> Path:
    """Mean time ("time") or ratio to VG ("ratio") against keys[0], one panel per
    scenario, with the 95 % CIs as error bars."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    column, low, high, label = {
        "time": ("time_mean_s", "time_ci_low_s", "time_ci_high_s", "mean task time (s)"),
        "ratio": ("ratio_to_vg", "ratio_ci_low", "ratio_ci_high", "time / VG's (paired)"),
    }[what]
    table = table.dropna(subset=[column]) if column in table else table.iloc[0:0]
    scenarios = list(dict.fromkeys(table["scenario"]))
    fig, axes = plt.subplots(
        1, max(1, len(scenarios)), figsize=(4.2 * max(1, len(scenarios)), 3.6), squeeze=False
    )
    ticks = list(dict.fromkeys(table[keys[0]])) if len(table) else []
    positions, names = _x_positions(sorted(ticks, key=str) if ticks else [])
    where = dict(zip(sorted(ticks, key=str), positions)) if names else None
    for ax, scenario in zip(axes[0], scenarios):
        for name, part in _lines(table[table["scenario"] == scenario], keys):
            x = [where[v] for v in part[keys[0]]] if where else part[keys[0]].to_numpy()
            y = part[column].to_numpy()
            err = np.vstack([y - part[low].to_numpy(), part[high].to_numpy() - y])
            ax.errorbar(x, y, yerr=np.nan_to_num(err), marker="o", capsize=3, label=name)
        if what == "ratio":
            ax.axhline(1.0, color="grey", lw=0.8, ls="--")
        if names:
            ax.set_xticks(positions, names)
        ax.set_title(scenario)
        ax.set_xlabel(keys[0])
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    if scenarios:
        axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    fig.savefig(path.with_suffix(".svg"))
    plt.close(fig)
    return path


def write(planned, ok: Dict[str, object], out: Path, jobs: int = 2) -> List[Path]:
    """Analyses the finished runs of the sweep and writes sweep.csv, sweep_summary.csv
    and the two figures (PNG and SVG) under `out`; returns the paths."""
    from navbench.analysis import pipeline

    run_dirs = [spec.out_dir for spec in ok.values()]
    _found, analysis = pipeline.analyse(run_dirs, jobs=jobs, progress=False)
    keys = planned.sweep.keys
    rows = tidy(planned, analysis.tasks)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    csv = rows.copy()
    for column in csv.columns:
        if csv[column].map(lambda v: isinstance(v, list)).any():
            csv[column] = csv[column].map(json.dumps)
    csv.to_csv(out / "sweep.csv", index=False)
    table = summary(rows, keys)
    table.to_csv(out / "sweep_summary.csv", index=False)
    # a line per value of the second grid axis; a tied key follows the first axis
    grid = [axis.key for axis in planned.sweep.axes]
    stem = grid[0].replace(".", "_")
    written = [out / "sweep.csv", out / "sweep_summary.csv"]
    written.append(figure(table, grid, "time", out / "figures" / f"time_vs_{stem}.png"))
    if "ratio_to_vg" in table:
        written.append(figure(table, grid, "ratio", out / "figures" / f"ratio_vs_{stem}.png"))
    return written
