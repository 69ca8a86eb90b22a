"""Runs -> the thesis's tables and figures in one call, for `navbench tables`, the end of
`navbench matrix` and `navbench demo`."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence

import pandas as pd


@dataclass
class Report:
    tables: Dict[str, pd.DataFrame]
    accounting: Dict
    table_files: List[Path] = field(default_factory=list)
    figure_files: List[Path] = field(default_factory=list)
    # every measured task (pipeline.Analysis.tasks): compare-thesis reads it
    tasks: Optional[pd.DataFrame] = None


def build(
    run_args: Sequence,
    out_dir: Path,
    baseline: str = "vg",
    seed: int = 20240601,
    jobs: int = 2,
    progress=True,
    figures: bool = True,
) -> Report:
    """The tables (and, with `figures`, the figures) of the runs, written under `out_dir`.
    `progress`: a Progress, or True / False (shown on a terminal / never)."""
    from navbench.analysis import pipeline, plots, table_formats, tables
    from navbench.analysis.progress import of as progress_of

    progress = progress_of(progress, "navbench tables")
    found, analysis = pipeline.analyse(run_args, jobs=jobs, progress=progress)
    progress.stage(f"tables of {len(analysis.tasks)} tasks (bootstrap CIs, tests)")
    built = tables.build_all(
        analysis.tasks,
        analysis.planning_us,
        baseline=baseline,
        seed=seed,
        plan_status=analysis.plan_status,
        planner_fault=analysis.planner_fault,
    )
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    files = table_formats.write(built, out_dir)
    (out_dir / "tasks.csv").write_text(table_formats.task_csv(analysis.tasks))
    files.append(out_dir / "tasks.csv")
    accounting = {
        "runs": analysis.runs,
        "tasks": int(len(analysis.tasks)),
        "counted": int(analysis.tasks["counted"].sum()),
        "halt_cut": int(analysis.tasks["halt_cut"].sum()),
        "outcomes": {k: int(v) for k, v in analysis.tasks["outcome"].value_counts().items()},
        "problems": analysis.problems,
        # hostile input the plausibility masks dropped, apart from the planner faults
        "hostile_dropped": dict(analysis.hostile_dropped),
    }
    figure_files = []
    if figures:
        progress.stage("figures")
        figure_files = plots.write_all(analysis, found, out_dir / "figures")
    return Report(built, accounting, files, figure_files, analysis.tasks)


def markdown(report: Report) -> str:
    from navbench.analysis import table_formats

    parts = []
    for name, table in report.tables.items():
        shown = table_formats.to_markdown(table_formats.display(name, table))
        parts.append(f"## {table_formats.TITLES[name]}\n\n{shown}")
    a = report.accounting
    parts.append(
        f"{a['tasks']} measured tasks in {a['runs']} runs: {a['counted']} counted, "
        f"{a['halt_cut']} cut by HALT (excluded), outcomes {a['outcomes']}; hostile "
        f"input dropped: {a.get('hostile_dropped') or 'none'}"
    )
    return "\n\n".join(parts)


def write_report(run_dirs: Sequence, out_dir: Path, jobs: int = 2, progress=True) -> Report:
    """Builds everything, prints the tables and the paths of every file written."""
    report = build(run_dirs, out_dir, jobs=jobs, progress=progress)
    print(markdown(report))
    print(f"\ntables: {Path(out_dir)} (CSV, Markdown, LaTeX; tasks.csv)")
    for path in report.figure_files:
        print(f"figure: {path}")
    return report
