"""The experiment matrix: scenarios x strategies x seeds, each run on its own private bus,
executed on dask.distributed (a LocalCluster bound to loopback, or an existing cluster).

Runs that already finished are skipped unless ``force``; a failed run is reported with its
reason and never stops the others.
"""

from __future__ import annotations

import itertools
import json
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, List, Optional, Sequence

from navbench import paths, runner

THESIS_SCENARIOS = (
    "simple_scene1", "simple_scene2", "simple_scene3",
    "redirected_scene1", "redirected_scene2", "redirected_scene3",
    "marking",
)
DEMO_STRATEGIES = ("vg", "tbb", "tbbes")


@dataclass
class MatrixResult:
    results: List[runner.RunResult]
    wall_time_s: float

    @property
    def failed(self) -> List[runner.RunResult]:
        return [r for r in self.results if not r.ok]


def scenario_paths(names: Sequence[str], demo: bool = False) -> List[Path]:
    """Scenario files by name (scenarios/thesis/NAME.yaml, or scenarios/demo/NAME.yaml with
    `demo`) or by path."""
    out = []
    for name in names:
        candidate = Path(name)
        if candidate.suffix in (".yaml", ".yml"):
            out.append(candidate)
            continue
        out.append(paths.repo_root() / "scenarios" / ("demo" if demo else "thesis") / f"{name}.yaml")
    return out


def specs(scenarios: Sequence[Path], strategies: Sequence[str], seeds: Sequence[int],
          out_root: Path, **kwargs) -> List[runner.RunSpec]:
    return [runner.RunSpec(scenario=Path(sc), strategy=st, seed=seed,
                           out_dir=Path(out_root) / Path(sc).stem / st / f"seed{seed}", **kwargs)
            for sc, st, seed in itertools.product(scenarios, strategies, seeds)]


def _progress(total: int, disable: bool):
    try:
        from tqdm import tqdm

        return tqdm(total=total, unit="run", disable=disable, file=sys.stderr,
                    bar_format="{l_bar}{bar}| {n_fmt}/{total_fmt} runs [{elapsed}<{remaining}]")
    except ImportError:  # the bar is a convenience, never a reason to fail
        class _Plain:
            def __init__(self):
                self.n = 0

            def update(self, k):
                self.n += k
                print(f"  {self.n}/{total} runs", file=sys.stderr)

            def set_postfix_str(self, _s):
                pass

            def close(self):
                pass

        return _Plain()


def check_specs(run_specs: Sequence[runner.RunSpec]) -> None:
    """Bad input fails before anything starts: one missing scenario should not surface
    after an hour of runs. Raises RunError."""
    import subprocess

    strategies = runner.known_strategies()
    keys = set()
    for spec in run_specs:
        if not Path(spec.scenario).is_file():
            raise runner.RunError(f"scenario file {spec.scenario} does not exist")
        if spec.strategy not in strategies:
            raise runner.RunError(f"unknown strategy '{spec.strategy}' "
                                  f"(known: {', '.join(strategies)})")
        if str(spec.out_dir) in keys:
            raise runner.RunError(f"two runs would share {spec.out_dir}")
        keys.add(str(spec.out_dir))
        runner.parse_fault(spec.fault)
    files = sorted({str(spec.scenario) for spec in run_specs})
    if files:
        coach = subprocess.run([str(paths.binary("navbench-coach")), "--check", *files],
                               capture_output=True, text=True, check=False)
        if coach.returncode != 0:
            raise runner.RunError((coach.stderr or coach.stdout).strip()
                                  or "invalid scenario")
    for spec in run_specs:
        root = Path(spec.out_dir)
        while not root.exists():
            root = root.parent
        if not root.is_dir() or not os.access(root, os.W_OK):
            raise runner.RunError(f"output directory {spec.out_dir} cannot be written "
                                  f"({root} is not a writable directory)")


def run_matrix(run_specs: Sequence[runner.RunSpec], jobs: int = 2,
               scheduler: Optional[str] = None, force: bool = False, quiet: bool = False,
               on_result: Optional[Callable[[runner.RunResult], None]] = None) -> MatrixResult:
    """Runs every spec, `jobs` at a time on a local cluster or on `scheduler`.

    Finished runs (manifest status ok) are skipped unless `force`; they are not sent to
    the cluster at all, so the ETA covers only the runs still to do.
    """
    check_specs(run_specs)
    if jobs < 1:
        raise runner.RunError(f"--jobs must be at least 1, got {jobs}")
    started = time.monotonic()
    results: List[runner.RunResult] = []
    todo = []
    for spec in run_specs:
        if not force and runner.finished(spec.out_dir):
            manifest = json.loads((Path(spec.out_dir) / runner.MANIFEST).read_text())
            results.append(runner.RunResult(spec, True, "", manifest, skipped=True))
        else:
            todo.append(spec)
    bar = _progress(len(todo), quiet)
    if not todo:
        bar.close()
        return MatrixResult(_in_order(results, run_specs), time.monotonic() - started)
    from dask.distributed import Client, LocalCluster, as_completed

    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        # One process per worker: each run is a subprocess tree anyway, and a thread per
        # worker keeps a worker from starting two runs at once. Loopback only.
        cluster = LocalCluster(n_workers=min(jobs, len(todo)), threads_per_worker=1,
                               processes=True, host="127.0.0.1", dashboard_address=None,
                               silence_logs=40)
        client = Client(cluster)
    try:
        # Longest runs first (by scenario file size, a proxy for its task count) so that
        # the last worker is not left alone with the longest scenario.
        order = sorted(todo, key=lambda sp: -Path(sp.scenario).stat().st_size)
        futures = {client.submit(runner.run_isolated, spec, force, pure=False,
                                 key=f"run-{spec.key()}"): spec for spec in order}
        for future in as_completed(futures):
            try:
                result = future.result()
            except Exception as error:  # noqa: BLE001 - the worker itself failed
                # run_isolated never raises for a failed run; this is the worker process
                # dying under it (KilledWorker) or the cluster losing it. One lost run
                # must not end the matrix: it is reported as failed like any other.
                result = runner.RunResult(futures[future], False,
                                          f"the dask worker running it failed: "
                                          f"{type(error).__name__}: {error}")
            results.append(result)
            bar.update(1)
            failed = len([r for r in results if not r.ok])
            if failed:
                bar.set_postfix_str(f"{failed} failed")
            if on_result:
                on_result(result)
    finally:
        bar.close()
        client.close()
        if cluster is not None:
            cluster.close()
    return MatrixResult(_in_order(results, run_specs), time.monotonic() - started)


def _in_order(results: List[runner.RunResult],
              run_specs: Sequence[runner.RunSpec]) -> List[runner.RunResult]:
    order = {spec.key(): i for i, spec in enumerate(run_specs)}
    return sorted(results, key=lambda r: order[r.spec.key()])
