"""The experiment matrix: scenarios x strategies x seeds, each run on its own private bus,
executed on dask.distributed (a LocalCluster bound to loopback, or an existing cluster).

Runs that already finished are skipped unless ``force``; a failed run is reported with its
reason and never stops the others.
"""

from __future__ import annotations

import contextlib
import itertools
import json
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, List, Optional, Sequence

from navbench import paths
from navbench.experiments import manifest, prepare, runner
from navbench.experiments.faults import parse_fault
from navbench.experiments.spec import RunResult, RunSpec, SpecError

THESIS_SCENARIOS = (
    "simple_scene1",
    "simple_scene2",
    "simple_scene3",
    "redirected_scene1",
    "redirected_scene2",
    "redirected_scene3",
    "marking",
)
DEMO_STRATEGIES = ("vg", "tbb", "tbbes")


@dataclass
class MatrixResult:
    results: List[RunResult]
    wall_time_s: float

    @property
    def failed(self) -> List[RunResult]:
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
        folder = "demo" if demo else "thesis"
        out.append(paths.repo_root() / "scenarios" / folder / f"{name}.yaml")
    return out


def specs(
    scenarios: Sequence[Path],
    strategies: Sequence[str],
    seeds: Sequence[int],
    out_root: Path,
    **kwargs,
) -> List[RunSpec]:
    return [
        RunSpec(
            scenario=Path(sc),
            strategy=st,
            seed=seed,
            out_dir=Path(out_root) / Path(sc).stem / st / f"seed{seed}",
            **kwargs,
        )
        for sc, st, seed in itertools.product(scenarios, strategies, seeds)
    ]


def strategy_params(run_specs: Sequence[RunSpec], items: Optional[Sequence[str]]) -> None:
    """STRATEGY=FILE items (--params): that strategy's parameter YAML for every run of it
    (e.g. the thesis's plain TBB: delay_margin: false, docs/strategies.md)."""
    strategies = {spec.strategy for spec in run_specs}
    for item in items or []:
        strategy, sep, file = item.partition("=")
        if not sep or strategy not in strategies:
            raise SpecError(
                f"--params '{item}': not STRATEGY=FILE with STRATEGY one of "
                f"the matrix's ({', '.join(sorted(strategies))})"
            )
        if not Path(file).is_file():
            raise SpecError(f"--params '{item}': parameter file {file} does not exist")
        for spec in run_specs:
            if spec.strategy == strategy:
                spec.params = Path(file)


def inject_faults(run_specs: Sequence[RunSpec], items: Optional[Sequence[str]]) -> None:
    """KEY=FAULT items (--fault, testing only, hidden from --help): RunSpec.fault for the
    run whose key (SCENARIO/STRATEGY/seedN) is KEY, so that a test can check that a matrix
    with one failing run completes the others and reports it (docs/reliability.md)."""
    by_key = {spec.key(): spec for spec in run_specs}
    for item in items or []:
        key, sep, fault = item.partition("=")
        if not sep or key not in by_key:
            raise SpecError(
                f"--fault '{item}': not KEY=FAULT with KEY one of the "
                f"runs ({', '.join(by_key)})"
            )
        parse_fault(fault)
        by_key[key].fault = fault


def _progress(total: int, disable: bool):
    try:
        from tqdm import tqdm

        return tqdm(
            total=total,
            unit="run",
            disable=disable,
            file=sys.stderr,
            bar_format="{l_bar}{bar}| {n_fmt}/{total_fmt} runs [{elapsed}<{remaining}]",
        )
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


def check_specs(run_specs: Sequence[RunSpec]) -> None:
    """Bad input fails before anything starts: one missing scenario should not surface
    after an hour of runs. Raises RunError."""
    import subprocess

    strategies = prepare.known_strategies()
    keys = set()
    for spec in run_specs:
        if not Path(spec.scenario).is_file():
            raise SpecError(f"scenario file {spec.scenario} does not exist")
        if spec.strategy not in strategies:
            raise SpecError(
                f"unknown strategy '{spec.strategy}' " f"(known: {', '.join(strategies)})"
            )
        prepare.check_seed(spec.seed)
        if str(spec.out_dir) in keys:
            raise SpecError(f"two runs would share {spec.out_dir}")
        keys.add(str(spec.out_dir))
        parse_fault(spec.fault)
    files = sorted({str(spec.scenario) for spec in run_specs})
    if files:
        coach = subprocess.run(
            [str(paths.binary("navbench-coach")), "--check", *files],
            capture_output=True,
            text=True,
            check=False,
        )
        if coach.returncode != 0:
            raise SpecError((coach.stderr or coach.stdout).strip() or "invalid scenario")
    for spec in run_specs:
        root = Path(spec.out_dir)
        while not root.exists():
            root = root.parent
        if not root.is_dir() or not os.access(root, os.W_OK):
            raise SpecError(
                f"output directory {spec.out_dir} cannot be written "
                f"({root} is not a writable directory)"
            )


@contextlib.contextmanager
def _client(scheduler: Optional[str], workers: int):
    """A dask client of the cluster at `scheduler`, or of a LocalCluster of `workers`."""
    from dask.distributed import Client, LocalCluster

    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        # One process per worker: each run is a subprocess tree anyway, and a thread per
        # worker keeps a worker from starting two runs at once. Loopback only.
        cluster = LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            # not None: distributed then serves its HTTP routes on every interface at
            # :8787; a random loopback port keeps the matrix off the real network
            dashboard_address="127.0.0.1:0",
            silence_logs=40,
        )
        client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _run_on(
    client,
    todo: Sequence[RunSpec],
    force: bool,
    bar,
    results: List[RunResult],
    on_result: Optional[Callable[[RunResult], None]],
) -> None:
    """Every spec of `todo` as runner.run_isolated on the cluster; results as they come."""
    from dask.distributed import as_completed

    try:
        # Longest runs first (by scenario file size, a proxy for its task count) so that
        # the last worker is not left alone with the longest scenario.
        order = sorted(todo, key=lambda sp: -Path(sp.scenario).stat().st_size)
        futures = {
            client.submit(
                runner.run_isolated, spec, force, pure=False, key=f"run-{spec.key()}"
            ): spec
            for spec in order
        }
        for future in as_completed(futures):
            try:
                result = future.result()
            except Exception as error:  # noqa: BLE001 - the worker itself failed
                # run_isolated never raises for a failed run; this is the worker process
                # dying under it (KilledWorker) or the cluster losing it. One lost run
                # must not end the matrix: it is reported as failed like any other.
                reason = f"the dask worker running it failed: {type(error).__name__}: {error}"
                result = RunResult(futures[future], False, reason)
                runner.mark_abandoned(futures[future], reason)
            results.append(result)
            bar.update(1)
            failed = len([r for r in results if not r.ok])
            if failed:
                bar.set_postfix_str(f"{failed} failed")
            if on_result:
                on_result(result)
    finally:
        bar.close()


def run_matrix(
    run_specs: Sequence[RunSpec],
    jobs: int = 2,
    scheduler: Optional[str] = None,
    force: bool = False,
    quiet: bool = False,
    on_result: Optional[Callable[[RunResult], None]] = None,
) -> MatrixResult:
    """Runs every spec, `jobs` at a time on a local cluster or on `scheduler`.

    Finished runs (manifest status ok) are skipped unless `force`; they are not sent to
    the cluster at all, so the ETA covers only the runs still to do.
    """
    check_specs(run_specs)
    if jobs < 1:
        raise SpecError(f"--jobs must be at least 1, got {jobs}")
    started = time.monotonic()
    results: List[RunResult] = []
    todo = []
    for spec in run_specs:
        if not force and manifest.finished(spec.out_dir):
            record = json.loads((Path(spec.out_dir) / manifest.MANIFEST).read_text())
            results.append(RunResult(spec, True, "", record, skipped=True))
        else:
            todo.append(spec)
    bar = _progress(len(todo), quiet)
    if not todo:
        bar.close()
        return MatrixResult(_in_order(results, run_specs), time.monotonic() - started)
    with _client(scheduler, min(jobs, len(todo))) as client:
        _run_on(client, todo, force, bar, results, on_result)
    return MatrixResult(_in_order(results, run_specs), time.monotonic() - started)


def _in_order(results: List[RunResult], run_specs: Sequence[RunSpec]) -> List[RunResult]:
    order = {spec.key(): i for i, spec in enumerate(run_specs)}
    return sorted(results, key=lambda r: order[r.spec.key()])
