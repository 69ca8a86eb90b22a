"""The experiment matrix: scenarios x strategies x seeds, each run on its own private bus,
executed on dask.distributed (a LocalCluster bound to loopback, or an existing cluster).

Runs that already finished are skipped unless ``force``; a failed run is reported with its
reason and never stops the others.
"""

from __future__ import annotations

import itertools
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


def run_matrix(run_specs: Sequence[runner.RunSpec], jobs: int = 2,
               scheduler: Optional[str] = None, force: bool = False, quiet: bool = False,
               on_result: Optional[Callable[[runner.RunResult], None]] = None) -> MatrixResult:
    """Runs every spec, `jobs` at a time on a local cluster or on `scheduler`."""
    from dask.distributed import Client, LocalCluster, as_completed

    # Bad input fails before anything starts: one missing scenario should not surface
    # after an hour of runs.
    strategies = runner.known_strategies()
    for spec in run_specs:
        if not Path(spec.scenario).is_file():
            raise runner.RunError(f"scenario file {spec.scenario} does not exist")
        if spec.strategy not in strategies:
            raise runner.RunError(f"unknown strategy '{spec.strategy}' "
                                  f"(known: {', '.join(strategies)})")
    started = time.monotonic()
    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        # One process per worker: each run is a subprocess tree anyway, and a thread per
        # worker keeps a worker from starting two runs at once. Loopback only.
        cluster = LocalCluster(n_workers=jobs, threads_per_worker=1, processes=True,
                               host="127.0.0.1", dashboard_address=None,
                               silence_logs=40)
        client = Client(cluster)
    results: List[runner.RunResult] = []
    bar = _progress(len(run_specs), quiet)
    try:
        futures = [client.submit(runner.run_isolated, spec, force, pure=False,
                                 key=f"run-{spec.key()}") for spec in run_specs]
        for future in as_completed(futures):
            result = future.result()
            results.append(result)
            bar.update(1)
            if not result.ok:
                bar.set_postfix_str(f"{len([r for r in results if not r.ok])} failed")
            if on_result:
                on_result(result)
    finally:
        bar.close()
        client.close()
        if cluster is not None:
            cluster.close()
    order = {spec.key(): i for i, spec in enumerate(run_specs)}
    results.sort(key=lambda r: order[r.spec.key()])
    return MatrixResult(results, time.monotonic() - started)
