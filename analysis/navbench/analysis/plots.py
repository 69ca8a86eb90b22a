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
from matplotlib.lines import Line2D  # noqa: E402

from navbench.analysis import dispersion as dispersion_mod  # noqa: E402
from navbench.analysis import field as field_sizes  # noqa: E402
from navbench.analysis import tables  # noqa: E402

# SSL field sizes per division, m (shared with the viewer)
FIELDS = field_sizes.FIELDS
ROBOT_RADIUS_M = field_sizes.ROBOT_RADIUS_M
MEAN_STYLE = {"marker": "^", "markerfacecolor": "#2e7d32", "markeredgecolor": "#2e7d32"}
MEDIAN_STYLE = {"color": "#ef6c00", "linewidth": 1.5}
# The planned trajectories of the trajectory figure: wide and strong, under the executed
# path (thin, dashed), so that both stay visible where they coincide
PLAN_STYLE = {"color": "#ff6d00", "linewidth": 2.2, "alpha": 0.8}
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
    ax.boxplot(data, showmeans=True, meanprops=MEAN_STYLE, medianprops=MEDIAN_STYLE)
    ax.set_xticks(range(1, len(names) + 1), names)
    ax.set_ylabel(METRIC_LABELS.get(metric, metric))
    ax.set_title(f"{METRIC_LABELS.get(metric, metric)} per strategy")
    ax.grid(axis="y", alpha=0.3)
    # what each mark of the box means, in the figure itself
    handles = [
        Line2D([], [], linestyle="none", **MEAN_STYLE, label="mean"),
        Line2D([], [], **MEDIAN_STYLE, label="median"),
        patches.Patch(facecolor="none", edgecolor="black", label="box: 25th-75th percentile"),
        Line2D([], [], color="black", label="whiskers: last point within 1.5 IQR"),
        Line2D(
            [],
            [],
            marker="o",
            linestyle="none",
            markerfacecolor="none",
            markeredgecolor="black",
            label="outliers",
        ),
    ]
    ax.legend(handles=handles, fontsize=7, loc="best", framealpha=0.85)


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
        ax.plot(plan[:, 1], plan[:, 2], **PLAN_STYLE, zorder=3, label="planned" if k == 0 else None)
    window = truth[(truth["utime"] >= t0) & (truth["utime"] <= t1)]
    me = window[(window["team"] == task["team"]) & (window["id"] == task["robot_id"])]
    ax.plot(
        me["x"],
        me["y"],
        color="black",
        linewidth=1.0,
        linestyle=(0, (4, 2)),
        zorder=4,
        label="executed",
    )
    first = window[window["utime"] == window["utime"].min()] if len(window) else window
    for r in first.itertuples():
        if (r.team, r.id) != (task["team"], task["robot_id"]):
            ax.add_patch(
                patches.Circle(
                    (r.x, r.y), ROBOT_RADIUS_M, color="#e53935" if r.team else "#1e88e5", zorder=2
                )
            )
    ax.plot(task["targets_x"], task["targets_y"], "x", color="red", zorder=5, label="targets")
    ax.plot([task["start_x"]], [task["start_y"]], "o", color="white", zorder=5, label="start")
    ax.legend(loc="upper right", fontsize=7)
    ax.set_title(f"{task['scenario']} / {task['strategy']}: task {task['task_id']}")


# The heat-map's cells on screen: Algorithm 1's 1 mm cells, pooled (largest value) into
# squares of this many cells, so a path stays visible at field scale.
HEATMAP_POOL_CELLS = 10
HEATMAP_PAD_M = 0.4


def _pooled(image: np.ndarray, factor: int) -> np.ndarray:
    """The largest value in each factor x factor block (the image is padded with zeros)."""
    h, w = image.shape
    padded = np.zeros((-(-h // factor) * factor, -(-w // factor) * factor))
    padded[:h, :w] = image
    return padded.reshape(padded.shape[0] // factor, factor, -1, factor).max(axis=(1, 3))


def _task_grid(task: pd.Series, telemetry: pd.DataFrame, samples: np.ndarray):
    """The Algorithm 1 raster of a task's Path Execution plans, or None without one."""
    from navbench.analysis import messages

    rows = np.asarray(task["telemetry_rows"], dtype=np.int64)
    state = telemetry["state"].to_numpy()[rows]
    rows = rows[state == messages.nbmsg.nav_telemetry_t.STATE_PATH_EXECUTION]
    starts = telemetry["sample_start"].to_numpy()[rows]
    counts = telemetry["num_samples"].to_numpy()[rows]
    keep = counts > 0
    if not keep.any():
        return None
    picks = np.concatenate([np.arange(s, s + c) for s, c in zip(starts[keep], counts[keep])])
    offsets = np.cumsum(counts[keep]) - counts[keep]
    return dispersion_mod.raster(samples[picks, 1:3], offsets)


def _scale_bar(ax, half_m: float) -> None:
    from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

    metres = next((m for m in (0.1, 0.2, 0.5, 1.0, 2.0) if m >= half_m / 4), 2.0)
    bar = AnchoredSizeBar(
        ax.transData, metres, f"{metres:g} m", "lower left", pad=0.4, color="white",
        frameon=False, size_vertical=half_m / 150,
    )  # fmt: skip
    ax.add_artist(bar)


def dispersion_heatmap(
    ax, task: pd.Series, telemetry: pd.DataFrame, samples: np.ndarray, division: str = "B"
) -> Optional[float]:
    """The final Algorithm 1 grid of one task on the field, coloured, with a colour bar
    and a scale bar (thesis fig. 24)."""
    draw_field(ax, division)
    grid = _task_grid(task, telemetry, samples)
    if grid is None:
        ax.set_title("no Path Execution cycle")
        return None
    image, extent = dispersion_mod.heatmap(grid, pad_cells=0)
    pooled = _pooled(image, HEATMAP_POOL_CELLS)
    cell_m = HEATMAP_POOL_CELLS * dispersion_mod.CELL_MM / 1000
    x0, y0 = extent[0], extent[2]
    extent = (x0, x0 + pooled.shape[1] * cell_m, y0, y0 + pooled.shape[0] * cell_m)
    shown = np.ma.masked_less_equal(pooled, 0.0)  # empty cells show the field
    drawn = ax.imshow(
        shown, origin="lower", extent=extent, cmap="inferno", vmin=0, vmax=1,
        interpolation="nearest", zorder=2,
    )  # fmt: skip
    bar = ax.figure.colorbar(drawn, ax=ax, fraction=0.046, pad=0.03)
    bar.set_label(f"cell value α (Algorithm 1; largest in each {cell_m * 100:.0f} cm cell)")
    # a window around the cells, square, so a straight path does not become a sliver
    cx, cy = (extent[0] + extent[1]) / 2, (extent[2] + extent[3]) / 2
    half = max(extent[1] - extent[0], extent[3] - extent[2]) / 2 + HEATMAP_PAD_M
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)
    _scale_bar(ax, half)
    ax.set_title(
        f"dispersion grid, task {task['task_id']} "
        f"(score {task.get('dispersion', float('nan')):.2f})"
    )
    return grid.total


def planning_histogram(ax, planning_us: Dict[str, np.ndarray], bins: int = 50) -> None:
    """Planning time per cycle, one histogram per strategy, ms, on a log axis (the
    strategies differ by orders of magnitude): the same log-spaced bins for all."""
    shown = {
        name: values[values > 0]
        for name in tables.strategy_order(planning_us)
        for values in [np.asarray(planning_us[name], dtype=float) * 1e-3]
    }
    every = np.concatenate([v for v in shown.values() if len(v)] or [np.ones(1)])
    edges = np.geomspace(every.min(), max(every.max(), every.min() * 1.01), bins + 1)
    for name, values in shown.items():
        if len(values):
            ax.hist(values, bins=edges, alpha=0.5, label=name, density=True)
    ax.set_xscale("log")
    ax.set_xlabel("planning time per cycle (ms, log scale)")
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
    dispersion_heatmap(ax, row, frames.telemetry, frames.samples, division=division)
    written += _save(fig, out, f"heatmap_{stem}")
    return written
