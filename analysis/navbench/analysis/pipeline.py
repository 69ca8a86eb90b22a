"""The analysis pipeline, shared by the CLI and notebooks: recorded runs -> one table of
measured tasks with their metrics, plus every cycle's planning time and plan status.

``analyse(arguments)`` is the whole thing from paths (run directories, logs, folders of
them); ``measure(runs)`` does it for runs already found (``discover.discover``).
"""

from __future__ import annotations

import contextlib
import json
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, Iterator, List, Optional, Sequence, Tuple

import numpy as np
import pandas as pd

from navbench.analysis.discover import Run, discover
from navbench.analysis.progress import Progress
from navbench.analysis.progress import of as progress_of


@dataclass
class Analysis:
    """Every measured task of every run, with its metrics, and per-run bookkeeping."""

    tasks: pd.DataFrame
    # strategy -> planning_time_us of every telemetry cycle
    planning_us: Dict[str, np.ndarray]
    problems: List[str] = field(default_factory=list)
    events: int = 0
    bytes_read: int = 0
    runs: int = 0
    # strategy -> plan_status of every telemetry cycle (nav_telemetry_t.PLAN_*; -1 in logs
    # from before the field)
    plan_status: Dict[str, np.ndarray] = field(default_factory=dict)
    # strategy -> planner_fault of every telemetry cycle (faults.py)
    planner_fault: Dict[str, np.ndarray] = field(default_factory=dict)
    # "implausible:CHANNEL" -> messages the plausibility masks dropped (hostile input)
    hostile_dropped: Dict[str, int] = field(default_factory=dict)


@dataclass
class RunMeasurement:
    """What one run contributes; small, so that it can come back from a worker process."""

    tasks: Optional[pd.DataFrame]  # None when the run has no measured task
    no_tasks: Optional[Exception]  # the NoTasksError then
    planning_us: Dict[str, np.ndarray]
    plan_status: Dict[str, np.ndarray]
    events: int
    bytes_read: int
    problems: List[str]
    planner_fault: Dict[str, np.ndarray] = field(default_factory=dict)
    hostile_dropped: Dict[str, int] = field(default_factory=dict)


def _by_strategy(run: Run, telemetry: pd.DataFrame, column: str) -> Dict[str, np.ndarray]:
    """`column` of every telemetry cycle, under the manifest's strategy (else the cycle's)."""
    if not len(telemetry):
        return {}
    label = run.manifest.get("strategy")
    if label:
        return {label: telemetry[column].to_numpy()}
    return {str(name): part[column].to_numpy() for name, part in telemetry.groupby("strategy")}


def measure_run(run: Run) -> RunMeasurement:
    """Reads, segments and measures one run (everything but the lower bound)."""
    from navbench.analysis import faults, logs, metrics, plan_status, settle, tasks

    table: Optional[pd.DataFrame] = None
    no_tasks: Optional[Exception] = None
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        frames = logs.read_frames(run.log_path, faults.own_planners(run.manifest), obstacles=False)
        try:
            table = tasks.segment(frames.task_events, frames.telemetry, run.manifest, run.name)
        except tasks.NoTasksError as error:
            no_tasks = error
        else:
            table = metrics.task_metrics(
                table, frames.telemetry, frames.samples, frames.truth, frames.game_events
            )
            table = settle.with_columns(table, frames.truth, frames.telemetry)
            table["planner_faults"] = faults.task_counts(table, frames.telemetry)
            table = plan_status.with_task_counts(table, frames.telemetry)
    problems = list(dict.fromkeys(str(w.message) for w in caught))
    return RunMeasurement(
        table,
        no_tasks,
        _by_strategy(run, frames.telemetry, "planning_time_us"),
        _by_strategy(run, frames.telemetry, "plan_status"),
        frames.events,
        frames.bytes_read,
        problems,
        _by_strategy(run, frames.telemetry, "planner_fault"),
        {k: v for k, v in frames.skipped.items() if k.startswith("implausible:")},
    )


@contextlib.contextmanager
def _measured(runs: Sequence[Run], jobs: int, progress: Progress) -> Iterator:
    """measure_run over `runs` in order, in `jobs` worker processes when that helps."""
    pool = None
    if jobs > 1 and len(runs) > 1:
        from concurrent.futures import ProcessPoolExecutor

        pool = ProcessPoolExecutor(max_workers=min(jobs, len(runs)))
        results = pool.map(measure_run, runs)
    else:
        results = map(measure_run, runs)
    results = progress.bar(results, total=len(runs), unit="run")
    try:
        yield results
    finally:
        if pool is not None:
            pool.shutdown(cancel_futures=True)


def _with_lower_bounds(
    tasks: pd.DataFrame, tool: Optional[Path], problems: List[str]
) -> pd.DataFrame:
    """lower_bound_s and time_over_bound from ONE navbench-traj process for every task
    (each run's own limits); drops the helper column `limits`."""
    from navbench.analysis import lower_bound

    queries: List[Tuple[pd.Index, List[dict]]] = []
    for limits, part in tasks.groupby(tasks["limits"].map(json.dumps), sort=False):
        queries.append((part.index, lower_bound.bound_queries(part, json.loads(limits))))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        bounds = lower_bound.lower_bounds([q for _, qs in queries for q in qs], tool)
    problems.extend(str(w.message) for w in caught)
    column = np.full(len(tasks), np.nan)
    offset = 0
    for index, qs in queries:
        column[np.asarray(index)] = bounds[offset : offset + len(qs)]
        offset += len(qs)
    tasks["lower_bound_s"] = column
    tasks["time_over_bound"] = tasks["total_time_s"] / tasks["lower_bound_s"]
    return tasks.drop(columns=["limits"])


def measure(
    runs: Sequence[Run], tool: Optional[Path] = None, progress=False, jobs: int = 1
) -> Analysis:
    """Reads every run (in `jobs` worker processes), segments and measures its tasks, then
    asks navbench-traj (`tool`) once for every task's lower bound. A run that cannot be
    read fails the whole call with its name; a run without tasks is skipped with a warning,
    unless no run has any (NoTasksError). `progress`: a Progress, or True / False (shown
    on a terminal / never)."""
    from navbench.analysis import plan_status

    tables, problems, empty = [], [], []
    planning: Dict[str, list] = {}
    statuses: Dict[str, list] = {}
    fault_flags: Dict[str, list] = {}
    hostile: Dict[str, int] = {}
    events = size = 0
    progress = progress_of(progress)
    progress.stage(f"reading {len(runs)} run(s), {jobs} at a time")
    with _measured(runs, jobs, progress) as results:
        for run, measured in zip(runs, results):
            problems.extend(p if run.name in p else f"{run.name}: {p}" for p in measured.problems)
            events += measured.events
            size += measured.bytes_read
            for name, n in measured.hostile_dropped.items():
                hostile[name] = hostile.get(name, 0) + n
            for name, values in measured.planner_fault.items():
                fault_flags.setdefault(name, []).append(values)
            if measured.tasks is None:
                empty.append(measured.no_tasks)
                continue
            measured.tasks["limits"] = [run.manifest.get("limits")] * len(measured.tasks)
            tables.append(measured.tasks)
            for name, values in measured.planning_us.items():
                planning.setdefault(name, []).append(values)
            for name, values in measured.plan_status.items():
                statuses.setdefault(name, []).append(values)
    if not tables:
        raise empty[0]
    problems.extend(f"{error} (run skipped)" for error in empty)
    progress.stage(f"lower bounds of {sum(len(t) for t in tables)} tasks (navbench-traj)")
    tasks = _with_lower_bounds(pd.concat(tables, ignore_index=True), tool, problems)
    # the plan status counts last, after every column the tables had before them
    tasks = tasks[
        [c for c in tasks.columns if c not in plan_status.TASK_COLUMNS]
        + list(plan_status.TASK_COLUMNS)
    ]
    for problem in problems:
        warnings.warn(problem, stacklevel=2)
    return Analysis(
        tasks,
        {k: np.concatenate(v) for k, v in planning.items()},
        problems,
        events,
        size,
        len(runs),
        {k: np.concatenate(v) for k, v in statuses.items()},
        {k: np.concatenate(v) for k, v in fault_flags.items()},
        hostile,
    )


def lower_bound_tool() -> Optional[Path]:
    """navbench-traj of the build, or None (the lower bound is then NaN, with a warning)."""
    from navbench import paths

    try:
        return paths.binary("navbench-traj")
    except FileNotFoundError:
        return None


def analyse(arguments: Sequence, jobs: int = 2, progress=True) -> Tuple[List[Run], Analysis]:
    """The runs named by `arguments` (run dirs, .lcmlog files or folders of them), found,
    read, segmented and measured."""
    found = discover([str(a) for a in arguments])
    return found, measure(found, lower_bound_tool(), progress=progress, jobs=jobs)
