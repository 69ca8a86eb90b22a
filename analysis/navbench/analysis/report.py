"""Runs -> the thesis's tables and figures in one call, for `navbench tables`, the end of
`navbench matrix` and `navbench demo`."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Sequence

import pandas as pd


@dataclass
class Report:
    tables: Dict[str, pd.DataFrame]
    accounting: Dict
    table_files: List[Path] = field(default_factory=list)
    figure_files: List[Path] = field(default_factory=list)


def build(
    run_args: Sequence,
    out_dir: Path,
    baseline: str = "vg",
    seed: int = 20240601,
    jobs: int = 2,
    progress: bool = True,
    figures: bool = True,
) -> Report:
    """The tables (and, with `figures`, the figures) of the runs, written under `out_dir`."""
    from navbench.analysis import pipeline, plots, table_formats, tables

    found, analysis = pipeline.analyse(run_args, jobs=jobs, progress=progress)
    built = tables.build_all(
        analysis.tasks,
        analysis.planning_us,
        baseline=baseline,
        seed=seed,
        plan_status=analysis.plan_status,
    )
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    files = table_formats.write(built, out_dir)
    # every task with the command that opens it in the viewer (navbench view)
    runs = {
        r.name: r.log_path.parent if r.log_path.name == "run.lcmlog" else r.log_path for r in found
    }
    tasks = table_formats.with_view(analysis.tasks, runs)
    (out_dir / "tasks.csv").write_text(table_formats.task_csv(tasks))
    (out_dir / "tasks.md").write_text(table_formats.task_markdown(tasks))
    files += [out_dir / "tasks.csv", out_dir / "tasks.md"]
    accounting = {
        "runs": analysis.runs,
        "tasks": int(len(analysis.tasks)),
        "counted": int(analysis.tasks["counted"].sum()),
        "halt_cut": int(analysis.tasks["halt_cut"].sum()),
        "outcomes": {k: int(v) for k, v in analysis.tasks["outcome"].value_counts().items()},
        "problems": analysis.problems,
    }
    figure_files = plots.write_all(analysis, found, out_dir / "figures") if figures else []
    return Report(built, accounting, files, figure_files)


def markdown(report: Report) -> str:
    from navbench.analysis import table_formats

    parts = []
    for name, table in report.tables.items():
        shown = table_formats.to_markdown(table_formats.display(name, table))
        parts.append(f"## {table_formats.TITLES[name]}\n\n{shown}")
    a = report.accounting
    parts.append(
        f"{a['tasks']} measured tasks in {a['runs']} runs: {a['counted']} counted, "
        f"{a['halt_cut']} cut by HALT (excluded), outcomes {a['outcomes']}"
    )
    return "\n\n".join(parts)


def write_report(run_dirs: Sequence, out_dir: Path, jobs: int = 2) -> Report:
    """Builds everything, prints the tables and the paths of every file written."""
    report = build(run_dirs, out_dir, jobs=jobs)
    print(markdown(report))
    print(f"\ntables: {Path(out_dir)} (CSV, Markdown, LaTeX; tasks.csv)")
    for path in report.figure_files:
        print(f"figure: {path}")
    return report
