"""``navbench bench``: the simulator's and the planner's Google Benchmarks, a lockstep
session on a real bus, and the analysis pipeline on synthetic runs; medians with same-run
baselines (docs/performance.md)."""

from __future__ import annotations

import json
import statistics
import subprocess
import tempfile
import time
from pathlib import Path
from typing import Dict, List, Optional, Sequence

from navbench import paths


def _run_json(argv: Sequence[str]) -> dict:
    done = subprocess.run(list(argv), capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise RuntimeError(f"{argv[0]} failed ({done.returncode}): {done.stderr.strip()[-500:]}")
    return json.loads(done.stdout)


def _scripted(name: str, *extra: str) -> List[str]:
    return [str(paths.binary("navbench-scripted")), "--name", name, *extra]


def physics_rtf(repetitions: int) -> dict:
    """Median real-time factor of physics + sensor model from the Google Benchmark."""
    report = _run_json(
        [
            str(paths.binary("navbench_sim_bench")),
            "--benchmark_format=json",
            f"--benchmark_repetitions={repetitions}",
            "--benchmark_report_aggregates_only=true",
        ]
    )
    rtf = {}
    for entry in report["benchmarks"]:
        if entry.get("aggregate_name") != "median" or "rtf" not in entry:
            continue
        for label in ("6v6", "11v11"):
            if label in entry["name"]:
                rtf[label] = round(float(entry["rtf"]), 1)
    return rtf


def lockstep_rtf(repetitions: int, sim_seconds: float) -> float:
    """Median real-time factor of navbench-sim with one echo participant on a real bus
    (the caller is on a private bus already)."""
    from navbench.experiments import session

    rtfs = []
    with tempfile.TemporaryDirectory(prefix="navbench-bench-") as tmp:
        for rep in range(repetitions):
            result = session.run_session(
                Path(tmp) / f"rep{rep}",
                ["--duration-s", str(sim_seconds), "--realism", "realistic"],
                [
                    (
                        "echo",
                        _scripted(
                            "echo", "--pattern", "idle", "--robots", "6", "--other-team-robots", "6"
                        ),
                    )
                ],
            )
            summary = result.sim_summary
            rtfs.append(summary["sim_time_s"] / summary["wall_time_s"])
    return round(statistics.median(rtfs), 1)


def bench_sim(repetitions: int, sim_seconds: float) -> dict:
    """Physics alone and the lockstep node on a real bus, with their ratio as the same-run
    baseline."""
    physics = physics_rtf(repetitions)
    lockstep = {"6v6": lockstep_rtf(repetitions, sim_seconds)}
    return {
        "physics_rtf": {k: physics[k] for k in ("6v6", "11v11") if k in physics},
        "lockstep_rtf": lockstep,
        "baseline": {
            "lockstep_over_physics_6v6": round(lockstep["6v6"] / physics["6v6"], 3)
            if physics.get("6v6")
            else None,
        },
        "repetitions": repetitions,
        "statistic": "median",
    }


def _planner_row(entry: dict, row: dict) -> None:
    case = entry["name"].split("/")[2]
    # Wall-clock figures are what a cycle costs; the CPU-clock ones leave out the time
    # the process was preempted, which is what a loaded 2-core machine adds to the p99.
    if case == "1robot":
        row["median_ms"] = round(entry["median_ms"], 4)
        row["p99_ms"] = round(entry["p99_ms"], 4)
        row["cpu_p99_ms"] = round(entry.get("cpu_p99_ms", float("nan")), 4)
    else:
        row["six_robots"] = {
            "median_ms_per_robot": round(entry["median_ms"], 4),
            "p99_ms_per_robot": round(entry["p99_ms"], 4),
            "cpu_p99_ms_per_robot": round(entry.get("cpu_p99_ms", float("nan")), 4),
            "team_cycle_median_ms": round(entry["cycle_median_ms"], 4),
        }


def bench_planner() -> dict:
    """Per-cycle planning time of every strategy (Google Benchmark, StrategyCycle): one robot
    among 11 moving robots, and 6 robots planned together (per robot and per team cycle)."""
    report = _run_json(
        [
            str(paths.binary("navbench_planner_bench")),
            "--benchmark_format=json",
            "--benchmark_filter=StrategyCycle",
        ]
    )
    out: dict = {}
    for entry in report["benchmarks"]:
        _planner_row(entry, out.setdefault(entry["name"].split("/")[1], {}))
    # Same-run baseline: VG, the thesis's reference strategy.
    base = out.get("vg", {}).get("median_ms")
    for row in out.values():
        if base and row.get("median_ms") is not None:
            row["ratio_to_vg_median"] = round(row["median_ms"] / base, 2)
    return out


def _cpu_s() -> float:
    import resource

    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.process_time() + children.ru_utime + children.ru_stime


def _synthetic_runs(root: Path, tasks: int, runs: int) -> List[Dict]:
    """`runs` synthetic run directories under `root`, `tasks` tasks in total, the strategies
    taking turns."""
    from navbench.analysis import synthetic

    strategies = ["vg", "tbb", "tbbes"]
    written = []
    per_run = max(1, tasks // runs)
    for k in range(runs):
        run_dir = root / f"run{k}"
        run_dir.mkdir()
        strategy = strategies[k % len(strategies)]
        scenario = f"synthetic-{k // len(strategies)}"
        written.append(
            synthetic.write_synthetic_run(
                run_dir / "run.lcmlog", per_run, strategy, scenario, seed=k
            )
        )
        (run_dir / "manifest.json").write_text(
            json.dumps({"scenario": scenario, "strategy": strategy, "seed": k})
        )
    return written


def bench_analysis(
    tasks: int = 300,
    repetitions: int = 3,
    runs: int = 3,
    workdir: Optional[Path] = None,
    jobs: int = 1,
) -> Dict:
    """Median throughput of the full pipeline (read, segment, metrics, tables) over
    `repetitions`, on `runs` synthetic runs of `tasks` tasks in total."""
    from navbench.analysis import discover, pipeline, tables

    with tempfile.TemporaryDirectory(prefix="navbench-bench-analysis-", dir=workdir) as tmp:
        written = _synthetic_runs(Path(tmp), tasks, runs)
        found = discover.discover([tmp])
        tool = pipeline.lower_bound_tool()
        walls, cpus = [], []
        for _ in range(repetitions):
            start, cpu = time.perf_counter(), _cpu_s()
            analysis = pipeline.measure(found, tool, jobs=jobs)
            tables.build_all(analysis.tasks, analysis.planning_us, plan_status=analysis.plan_status)
            walls.append(time.perf_counter() - start)
            cpus.append(_cpu_s() - cpu)
    wall = statistics.median(walls)
    events = sum(w["events"] for w in written)
    size = sum(w["bytes"] for w in written)
    return {
        "events_per_s": round(events / wall),
        "mb_per_s": round(size / 1e6 / wall, 2),
        "tasks_per_s": round(len(analysis.tasks) / wall, 1),
        "wall_s": round(wall, 3),
        # CPU time of this process and its finished workers: on a shared, busy machine
        # this is the steadier figure
        "cpu_s": round(statistics.median(cpus), 3),
        "tasks": int(len(analysis.tasks)),
        "events": events,
        "log_mb": round(size / 1e6, 1),
        "runs": runs,
        "repetitions": repetitions,
        "statistic": "median",
        "jobs": jobs,
        "lower_bound_tool": tool is not None,
    }


E2E_SCENARIO = "scenarios/thesis/simple_scene2.yaml"


def _e2e_row(manifest: Dict, out: Path) -> Dict:
    """One run's factors and per-process CPU per simulated second, from its manifest."""
    sim_s = manifest["sim_time_s"]
    loop_s = json.loads((out / "sim_summary.json").read_text()).get("wall_time_s")
    return {
        "run_factor": manifest["real_time_factor"],
        "loop_factor": round(sim_s / loop_s, 2) if loop_s else None,
        "sim_time_s": sim_s,
        "wall_time_s": manifest["wall_time_s"],
        "cpu_s": manifest["cpu_s"],
        "log_mb_per_sim_s": round(manifest["log_bytes"] / 1e6 / sim_s, 3),
        "cpu_ms_per_sim_s": {
            name: round(1000 * proc["cpu_s"] / sim_s, 1)
            for name, proc in manifest["processes"].items()
            if proc.get("cpu_s") is not None
        },
    }


def bench_e2e(
    repetitions: int = 3,
    scenario: str = E2E_SCENARIO,
    strategy: str = "tbbes",
    seed: int = 1,
    workdir: Optional[Path] = None,
) -> Dict:
    """Median real-time factor of one whole lockstep run (every process and the recorder;
    the manifest's wall time, start-up and shutdown included) over `repetitions`, with the
    CPU each process spent per second of sim time. Must run on a private bus."""
    from navbench.experiments import runner
    from navbench.experiments.spec import RunSpec

    rows = []
    with tempfile.TemporaryDirectory(prefix="navbench-bench-e2e-", dir=workdir) as tmp:
        for k in range(repetitions):
            out = Path(tmp) / f"run{k}"
            spec = RunSpec(paths.repo_root() / scenario, strategy, seed, out)
            result = runner.run_one(spec, force=True, quiet=True)
            if not result.ok:
                raise RuntimeError(f"bench e2e: run {k} failed: {result.reason}")
            rows.append(_e2e_row(result.manifest, out))
    median = statistics.median
    names = rows[0]["cpu_ms_per_sim_s"].keys()
    return {
        "run_factor": median(r["run_factor"] for r in rows),
        "loop_factor": median(r["loop_factor"] or 0.0 for r in rows),
        "cpu_ms_per_sim_s": {n: median(r["cpu_ms_per_sim_s"][n] for r in rows) for n in names},
        "log_mb_per_sim_s": median(r["log_mb_per_sim_s"] for r in rows),
        "sim_time_s": rows[0]["sim_time_s"],
        "runs": rows,
        "scenario": scenario,
        "strategy": strategy,
        "seed": seed,
        "repetitions": repetitions,
        "statistic": "median",
    }
