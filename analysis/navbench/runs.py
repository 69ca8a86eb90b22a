"""Runs: a run directory is ``run.lcmlog`` + ``manifest.json``; a bare ``.lcmlog`` works too.

The manifest (issue 6) says what the run was (scenario, strategy, seed, limits...). Without
one, the strategy comes from the telemetry's ``strategy`` field and the scenario from
``task_event_t.scenario``, so a log recorded by hand is analysed the same way.
"""

from __future__ import annotations

import json
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence

import numpy as np
import pandas as pd

LOG_NAME = "run.lcmlog"
MANIFEST_NAME = "manifest.json"


class RunError(ValueError):
    """RUNS arguments that name nothing analysable."""


@dataclass
class Run:
    log_path: Path
    manifest: Dict = field(default_factory=dict)

    @property
    def name(self) -> str:
        """Unique within a matrix: runs live in SCENARIO/STRATEGY/seedN directories, so the
        last directory alone ("seed1") would name many runs the same."""
        if self.log_path.name == LOG_NAME:
            parts = self.log_path.parent.parts
            if len(parts) >= 3 and parts[-1].startswith("seed"):
                return "/".join(parts[-3:])
            return parts[-1]
        return self.log_path.stem


def _manifest_for(log_path: Path) -> Dict:
    candidate = log_path.parent / MANIFEST_NAME
    if log_path.name != LOG_NAME or not candidate.exists():
        return {}
    try:
        manifest = json.loads(candidate.read_text())
    except (OSError, json.JSONDecodeError) as error:
        raise RunError(f"{candidate}: not a readable JSON manifest ({error})") from error
    if not isinstance(manifest, dict):
        raise RunError(f"{candidate}: the manifest must be a JSON object")
    return manifest


def discover(arguments: Sequence[str]) -> List[Run]:
    """Runs named by `arguments`: run dirs, .lcmlog files, or directories holding either."""
    found: List[Path] = []
    for argument in arguments:
        path = Path(argument)
        if not path.exists():
            raise RunError(f"{path}: no such run directory or log")
        if path.is_file():
            found.append(path)
        elif (path / LOG_NAME).exists():
            found.append(path / LOG_NAME)
        else:
            logs = sorted(p for p in path.rglob("*.lcmlog") if p.is_file())
            if not logs:
                raise RunError(f"{path}: holds no run directory and no .lcmlog file")
            found.extend(logs)
    unique = list(dict.fromkeys(p.resolve() for p in found))
    return [Run(p, _manifest_for(p)) for p in unique]


# ---- the pipeline: runs -> one task table ----------------------------------------------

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


def analyse_run(run: Run):
    """(tasks with metrics, planning times by strategy, events, bytes, problems) of one run;
    the tasks are a NoTasksError when the run has none. Returns only small things, so it
    can run in a worker process."""
    from navbench import logs, metrics, tasks as tasks_mod

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        frames = logs.read_frames(run.log_path)
        try:
            table = tasks_mod.segment(frames.task_events, frames.telemetry, run.manifest,
                                      run.name)
        except tasks_mod.NoTasksError as error:
            table = error
        else:
            table = metrics.task_metrics(table, frames.telemetry, frames.samples,
                                         frames.truth, frames.game_events)
    problems = list(dict.fromkeys(str(w.message) for w in caught))
    planning: Dict[str, np.ndarray] = {}
    if len(frames.telemetry):
        label = run.manifest.get("strategy")
        tel = frames.telemetry
        if label:
            planning[label] = tel["planning_time_us"].to_numpy()
        else:
            for name, part in tel.groupby("strategy"):
                planning[str(name)] = part["planning_time_us"].to_numpy()
    return table, planning, frames.events, frames.bytes_read, problems


def analyse(runs: Sequence[Run], tool: Optional[Path] = None, progress: bool = False,
            jobs: int = 1) -> Analysis:
    """Reads every run (in `jobs` worker processes), segments and measures its tasks, then
    asks navbench-traj once for every task's lower bound. A run that cannot be read fails
    the whole call with its name; a run without tasks is skipped with a warning, unless no
    run has any (NoTasksError)."""
    from navbench import metrics

    tables, planning, problems, empty = [], {}, [], []
    events = size = 0
    if jobs > 1 and len(runs) > 1:
        from concurrent.futures import ProcessPoolExecutor

        pool = ProcessPoolExecutor(max_workers=min(jobs, len(runs)))
        results = pool.map(analyse_run, runs)
    else:
        pool = None
        results = map(analyse_run, runs)
    if progress:
        from tqdm import tqdm
        results = tqdm(results, total=len(runs), desc="runs", unit="run", disable=None)
    try:
        for run, (table, plan, n_events, n_bytes, run_problems) in zip(runs, results):
            problems.extend(p if run.name in p else f"{run.name}: {p}" for p in run_problems)
            events += n_events
            size += n_bytes
            if isinstance(table, Exception):
                empty.append(table)
                continue
            table["limits"] = [run.manifest.get("limits")] * len(table)
            tables.append(table)
            for name, values in plan.items():
                planning.setdefault(name, []).append(values)
    finally:
        if pool is not None:
            pool.shutdown(cancel_futures=True)
    if not tables:
        raise empty[0]
    problems.extend(f"{error} (run skipped)" for error in empty)
    tasks = pd.concat(tables, ignore_index=True)
    queries = []
    for limits, part in tasks.groupby(tasks["limits"].map(json.dumps), sort=False):
        queries.append((part.index, metrics.bound_queries(part, json.loads(limits))))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        flat = [q for _, qs in queries for q in qs]
        bounds = metrics.lower_bounds(flat, tool)
    problems.extend(str(w.message) for w in caught)
    column = np.full(len(tasks), np.nan)
    offset = 0
    for index, qs in queries:
        column[np.asarray(index)] = bounds[offset:offset + len(qs)]
        offset += len(qs)
    tasks["lower_bound_s"] = column
    tasks["time_over_bound"] = tasks["total_time_s"] / tasks["lower_bound_s"]
    tasks = tasks.drop(columns=["limits"])
    for problem in problems:
        warnings.warn(problem, stacklevel=2)
    return Analysis(tasks, {k: np.concatenate(v) for k, v in planning.items()}, problems,
                    events, size, len(runs))
