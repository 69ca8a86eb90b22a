"""Figures: every function draws on the ``ax`` it is given; ``write_all`` makes the files
(PNG and SVG, predictable names) for ``navbench plot``."""

from __future__ import annotations

from pathlib import Path
from typing import Dict, List, Optional, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches as patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from navbench.analysis import dispersion as dispersion_mod  # noqa: E402
from navbench.analysis import tables  # noqa: E402

# SSL field sizes (common/src/field.cpp), m
FIELDS = {
    "B": {
        "length": 9.0,
        "width": 6.0,
        "defense_width": 2.0,
        "defense_depth": 1.0,
        "goal_width": 1.0,
        "goal_depth": 0.18,
        "boundary": 0.3,
        "circle": 0.5,
    },
    "A": {
        "length": 12.0,
        "width": 9.0,
        "defense_width": 3.6,
        "defense_depth": 1.8,
        "goal_width": 1.8,
        "goal_depth": 0.18,
        "boundary": 0.3,
        "circle": 0.5,
    },
}
ROBOT_RADIUS_M = 0.09
METRIC_LABELS = {
    "total_time_s": "total time (s)",
    "avg_speed_mps": "average speed (m/s)",
    "dispersion": "dispersion",
    "time_over_bound": "time / lower bound",
}


def draw_field(ax, division: str = "B") -> None:
    """Field lines, centre circle, defense areas and goals (blue defends negative x)."""
    f = FIELDS[division.upper()]
    half_l, half_w = f["length"] / 2, f["width"] / 2
    b = f["boundary"]
    ax.add_patch(
        patches.Rectangle(
            (-half_l - b, -half_w - b),
            f["length"] + 2 * b,
            f["width"] + 2 * b,
            color="#2e7d32",
            zorder=0,
        )
    )
    line = {"fill": False, "edgecolor": "white", "linewidth": 1.0, "zorder": 1}
    ax.add_patch(patches.Rectangle((-half_l, -half_w), f["length"], f["width"], **line))
    ax.plot([0, 0], [-half_w, half_w], color="white", linewidth=1.0, zorder=1)
    ax.add_patch(patches.Circle((0, 0), f["circle"], **line))
    for sign, colour in ((-1, "#1565c0"), (1, "#f9a825")):
        x_line = sign * half_l
        x_in = x_line - sign * f["defense_depth"]
        ax.add_patch(
            patches.Rectangle(
                (min(x_line, x_in), -f["defense_width"] / 2),
                f["defense_depth"],
                f["defense_width"],
                **line,
            )
        )
        x_goal = x_line if sign > 0 else x_line - f["goal_depth"]
        ax.add_patch(
            patches.Rectangle(
                (x_goal, -f["goal_width"] / 2),
                f["goal_depth"],
                f["goal_width"],
                fill=False,
                edgecolor=colour,
                linewidth=2.0,
                zorder=1,
            )
        )
    ax.set_xlim(-half_l - b, half_l + b)
    ax.set_ylim(-half_w - b, half_w + b)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def distribution(ax, tasks: pd.DataFrame, metric: str) -> None:
    """Box plot per strategy of one metric over every counted task (thesis figs. 28-30)."""
    counted = tasks[tasks["counted"]]
    names = tables.strategy_order(counted["strategy"].unique())
    data = [counted.loc[counted["strategy"] == n, metric].dropna().to_numpy() for n in names]
    ax.boxplot(data, showmeans=True)
    ax.set_xticks(range(1, len(names) + 1), names)
    ax.set_ylabel(METRIC_LABELS.get(metric, metric))
    ax.set_title(f"{METRIC_LABELS.get(metric, metric)} per strategy")
    ax.grid(axis="y", alpha=0.3)


def trajectory(
    ax,
    task: pd.Series,
    truth: pd.DataFrame,
    telemetry: pd.DataFrame,
    samples: np.ndarray,
    every: int = 10,
    division: str = "B",
) -> None:
    """Executed (truth) path against the planned trajectories of every `every`-th cycle,
    with the other robots at the task's start as obstacles."""
    draw_field(ax, division)
    t0, t1 = task["start_utime"], task["end_utime"]
    rows = np.asarray(task["telemetry_rows"], dtype=np.int64)
    for k, r in enumerate(rows[::every]):
        start, count = telemetry["sample_start"].iat[r], telemetry["num_samples"].iat[r]
        plan = samples[start : start + count]
        ax.plot(
            plan[:, 1],
            plan[:, 2],
            color="#ffcc80",
            linewidth=0.6,
            alpha=0.7,
            zorder=2,
            label="planned" if k == 0 else None,
        )
    window = truth[(truth["utime"] >= t0) & (truth["utime"] <= t1)]
    me = window[(window["team"] == task["team"]) & (window["id"] == task["robot_id"])]
    ax.plot(me["x"], me["y"], color="black", linewidth=1.5, zorder=3, label="executed")
    first = window[window["utime"] == window["utime"].min()] if len(window) else window
    for r in first.itertuples():
        if (r.team, r.id) != (task["team"], task["robot_id"]):
            ax.add_patch(
                patches.Circle(
                    (r.x, r.y), ROBOT_RADIUS_M, color="#e53935" if r.team else "#1e88e5", zorder=2
                )
            )
    ax.plot(task["targets_x"], task["targets_y"], "x", color="red", zorder=4, label="targets")
    ax.plot([task["start_x"]], [task["start_y"]], "o", color="white", zorder=4, label="start")
    ax.legend(loc="upper right", fontsize=7)
    ax.set_title(f"{task['scenario']} / {task['strategy']}: task {task['task_id']}")


def dispersion_heatmap(
    ax, task: pd.Series, telemetry: pd.DataFrame, samples: np.ndarray
) -> Optional[float]:
    """The final Algorithm 1 grid of one task in grey scale (thesis fig. 24)."""
    from navbench.analysis import messages

    rows = np.asarray(task["telemetry_rows"], dtype=np.int64)
    state = telemetry["state"].to_numpy()[rows]
    rows = rows[state == messages.nbmsg.nav_telemetry_t.STATE_PATH_EXECUTION]
    starts = telemetry["sample_start"].to_numpy()[rows]
    counts = telemetry["num_samples"].to_numpy()[rows]
    keep = counts > 0
    if not keep.any():
        ax.set_title("no Path Execution cycle")
        return None
    picks = np.concatenate([np.arange(s, s + c) for s, c in zip(starts[keep], counts[keep])])
    offsets = np.cumsum(counts[keep]) - counts[keep]
    grid = dispersion_mod.raster(samples[picks, 1:3], offsets)
    image, extent = dispersion_mod.heatmap(grid)
    ax.imshow(
        image, origin="lower", extent=extent, cmap="gray_r", vmin=0, vmax=1, interpolation="nearest"
    )
    # a square window around the cells, so a straight path does not become a sliver
    cx, cy = (extent[0] + extent[1]) / 2, (extent[2] + extent[3]) / 2
    half = max(extent[1] - extent[0], extent[3] - extent[2]) / 2
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(
        f"dispersion grid, task {task['task_id']} "
        f"(score {task.get('dispersion', float('nan')):.2f})"
    )
    return grid.total


def planning_histogram(ax, planning_us: Dict[str, np.ndarray], bins: int = 50) -> None:
    """Planning time per cycle, one histogram per strategy, ms."""
    for name in tables.strategy_order(planning_us):
        values = np.asarray(planning_us[name], dtype=float) * 1e-3
        if len(values):
            ax.hist(values, bins=bins, alpha=0.5, label=name, density=True)
    ax.set_xlabel("planning time per cycle (ms)")
    ax.set_ylabel("density")
    ax.legend()
    ax.set_title("planning time per strategy")


def _save(fig, out: Path, stem: str) -> List[Path]:
    paths = [out / f"{stem}.png", out / f"{stem}.svg"]
    for path in paths:
        fig.savefig(path, dpi=150, bbox_inches="tight")
    plt.close(fig)
    return paths


def default_task(tasks: pd.DataFrame) -> int:
    """The row of the task the trajectory and heat-map figures show without --task: among
    the counted tasks (all, if none is), a redirected one (1 to 5 target changes, if any
    is) with the longest start-to-target distance; the first such row on a tie. So the
    figure shows a changing plan rather than a short hop or a marking task's per-cycle
    retargeting (cli/analysis.py's --task help says the same)."""
    pool = tasks[tasks["counted"]] if tasks["counted"].any() else tasks
    redirected = pool[(pool["n_target_changes"] >= 1) & (pool["n_target_changes"] <= 5)]
    pool = redirected if len(redirected) else pool
    span = (pool["start_x"] - pool["target_x"]) ** 2 + (pool["start_y"] - pool["target_y"]) ** 2
    ranked = pool.assign(_span=span).sort_values("_span", ascending=False, kind="stable")
    return int(ranked.index[0])


def write_all(analysis, runs: Sequence, out: Path, task: Optional[int] = None) -> List[Path]:
    """Every figure for `analysis`: distributions, planning time, approach and settle per
    strategy, and the trajectory and dispersion heat-map of one task (row `task` of the
    task table, else default_task)."""
    from navbench.analysis import logs

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written: List[Path] = []
    tasks = analysis.tasks
    for metric, stem in (
        ("total_time_s", "distribution_total_time"),
        ("avg_speed_mps", "distribution_avg_speed"),
        ("dispersion", "distribution_dispersion"),
        ("time_over_bound", "distribution_time_over_bound"),
    ):
        fig, ax = plt.subplots(figsize=(6, 4))
        distribution(ax, tasks, metric)
        written += _save(fig, out, stem)
    fig, ax = plt.subplots(figsize=(6, 4))
    planning_histogram(ax, analysis.planning_us)
    written += _save(fig, out, "planning_time")
    from navbench.analysis import thesis_plot

    # where each strategy's time goes: approach and settle (settle.py)
    written += thesis_plot.write_settle(tasks, out)
    if task is None:
        task = default_task(tasks)
    if task not in tasks.index:
        raise ValueError(f"--task {task}: no such task row (0..{len(tasks) - 1})")
    row = tasks.loc[task]
    run = next(r for r in runs if r.name == row["run"])
    frames = logs.read_frames(run.log_path)
    division = str(run.manifest.get("division", "B"))
    stem = "".join(
        c if c.isalnum() or c in "-_" else "_" for c in f"{row['run']}_task{row['task_id']}"
    )
    fig, ax = plt.subplots(figsize=(9, 6))
    trajectory(ax, row, frames.truth, frames.telemetry, frames.samples, division=division)
    written += _save(fig, out, f"trajectory_{stem}")
    fig, ax = plt.subplots(figsize=(7, 5))
    dispersion_heatmap(ax, row, frames.telemetry, frames.samples)
    written += _save(fig, out, f"heatmap_{stem}")
    return written
