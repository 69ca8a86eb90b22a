"""Figures of compare-thesis and of the approach/settle split; each draw function takes the
``ax`` it draws on."""

from __future__ import annotations

from pathlib import Path
from typing import Dict, List

import numpy as np
import pandas as pd

from navbench.analysis import plots, tables

COLOURS = {"tbb": "tab:orange", "tbbes": "tab:green", "vg": "tab:blue"}


def forest(ax, frame: pd.DataFrame, label: str) -> None:
    """One row per scenario: TBB/VG and TBBES/VG with their 95 % CI (filled marker), and
    the thesis's ratio (open marker); ratio 1 is the dashed line."""
    scenarios = list(dict.fromkeys(frame["scenario"]))
    offsets = {"tbb": -0.15, "tbbes": 0.15}
    for strategy, offset in offsets.items():
        part = frame[frame["strategy"] == strategy].set_index("scenario").reindex(scenarios)
        y = np.arange(len(scenarios)) + offset
        low = (part["ratio"] - part["ci_low"]).clip(lower=0).fillna(0)
        high = (part["ci_high"] - part["ratio"]).clip(lower=0).fillna(0)
        ax.errorbar(
            part["ratio"],
            y,
            xerr=[low, high],
            fmt="o",
            color=COLOURS[strategy],
            label=f"{strategy.upper()}/VG navbench",
            capsize=3,
        )
        ax.plot(
            part["thesis"],
            y,
            "D",
            mfc="none",
            color=COLOURS[strategy],
            label=f"{strategy.upper()}/VG thesis",
        )
    ax.axvline(1.0, color="grey", linestyle="--", linewidth=1)
    ax.set_yticks(np.arange(len(scenarios)))
    ax.set_yticklabels(scenarios)
    ax.invert_yaxis()
    ax.set_xlabel(f"{label}: strategy / VG (mean ratio, 95 % CI)")


def write_forest(frames: Dict[str, pd.DataFrame], stem: Path) -> List[Path]:
    """One figure, a panel per metric (frames: metric -> thesis_report.forest)."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(frames), figsize=(5 * len(frames), 4.5), sharey=True)
    axes = np.atleast_1d(axes)
    for ax, (metric, frame) in zip(axes, frames.items()):
        forest(ax, frame, plots.METRIC_LABELS.get(metric, metric))
    axes[0].legend(fontsize=7, loc="best")
    return _save(fig, stem)


def settle_split(ax, tasks: pd.DataFrame, scenario_kind: str = "") -> None:
    """Mean approach and settle time per strategy (stacked bars, s), finished tasks of the
    scenarios whose name contains `scenario_kind`."""
    done = tasks[tasks["counted"] & (tasks["outcome"] == "finish")]
    if scenario_kind:
        done = done[done["scenario"].str.contains(scenario_kind)]
    names = tables.strategy_order(done["strategy"].unique())
    approach = [done.loc[done["strategy"] == n, "approach_s"].mean() for n in names]
    settle = [done.loc[done["strategy"] == n, "settle_s"].mean() for n in names]
    x = np.arange(len(names))
    ax.bar(x, approach, color="tab:blue", label="approach (Start to first in tolerance)")
    ax.bar(x, settle, bottom=approach, color="tab:red", label="settle (to Finish)")
    ax.set_xticks(x)
    ax.set_xticklabels([n.upper() for n in names])
    ax.set_ylabel("mean time per task (s)")
    ax.set_title(scenario_kind or "all scenarios")


def settle_scatter(ax, tasks: pd.DataFrame, strategy: str) -> None:
    """One strategy's tasks: settle time against overshoot, the colour the re-entries."""
    mine = tasks[tasks["counted"] & (tasks["strategy"] == strategy)]
    points = ax.scatter(
        mine["overshoot_m"] * 100.0, mine["settle_s"], c=mine["reentries"], cmap="viridis", s=12
    )
    ax.figure.colorbar(points, ax=ax, label="re-entries into the tolerance")
    ax.set_xlabel("overshoot past the goal (cm)")
    ax.set_ylabel("settle time (s)")
    ax.set_title(strategy.upper())


def write_settle(tasks: pd.DataFrame, out: Path) -> List[Path]:
    """settle_split for simple, redirected and marking scenes; a scatter per strategy."""
    import matplotlib.pyplot as plt

    written: List[Path] = []
    fig, axes = plt.subplots(1, 3, figsize=(13, 4), sharey=True)
    for ax, kind in zip(axes, ("simple", "redirected", "marking")):
        settle_split(ax, tasks, kind)
    axes[0].legend(fontsize=7)
    written += _save(fig, Path(out) / "settle_split")
    for strategy in tables.strategy_order(tasks["strategy"].unique()):
        fig, ax = plt.subplots(figsize=(5, 4))
        settle_scatter(ax, tasks, strategy)
        written += _save(fig, Path(out) / f"settle_{strategy.lower()}")
    return written


def _save(fig, stem: Path) -> List[Path]:
    import matplotlib.pyplot as plt

    stem.parent.mkdir(parents=True, exist_ok=True)
    written = []
    for suffix in (".png", ".svg"):
        path = stem.with_suffix(suffix)
        fig.savefig(path, dpi=150, bbox_inches="tight")
        written.append(path)
    plt.close(fig)
    return written
