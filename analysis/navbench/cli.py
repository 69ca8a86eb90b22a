"""The navbench command line (also reached through ./navbench). Errors are handled once,
here: one clear line and a non-zero exit."""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path
from typing import List, Optional, Sequence

from navbench import bus, paths


def _out_dir(args, default_name: str) -> Path:
    if args.out:
        return Path(args.out)
    stamp = time.strftime("%Y%m%d-%H%M%S")
    return paths.repo_root() / "runs" / f"{default_name}-{stamp}"


def _enter_bus(args) -> None:
    bus.enter(getattr(args, "host_bus", False))


def _scripted(name: str, *extra: str) -> List[str]:
    return [str(paths.binary("navbench-scripted")), "--name", name, *extra]


def cmd_demo(args) -> int:
    """The demo matrix: every scenario in its demo version x VG, TBB, TBBES, each run on its
    own private bus, then the thesis's tables and figures."""
    from navbench import matrix, report

    out = _out_dir(args, "demo")
    strategies = args.strategies.split(",")
    scenarios = matrix.scenario_paths(matrix.THESIS_SCENARIOS, demo=True)
    specs = matrix.specs(scenarios, strategies, [args.seed], out)
    print(f"navbench demo: {len(specs)} lockstep runs ({len(scenarios)} demo scenarios x "
          f"{', '.join(strategies)}), {args.jobs} at a time, each on its own isolated bus "
          f"-> {out}", file=sys.stderr)
    result = matrix.run_matrix(specs, jobs=args.jobs, force=True, quiet=args.quiet)
    for failed in result.failed:
        print(f"navbench demo: FAILED {failed.spec.key()}: "
              f"{failed.reason.splitlines()[0] if failed.reason else '?'} ({failed.spec.out_dir})",
              file=sys.stderr)
    ok = [r.spec.out_dir for r in result.results if r.ok]
    if not ok:
        raise RuntimeError("every demo run failed; see the stderr logs under " + str(out))
    sim_s = sum(r.manifest.get("sim_time_s") or 0.0 for r in result.results if r.ok)
    print(f"navbench demo: {len(ok)} of {len(specs)} runs ok, {sim_s:.0f} s of sim time in "
          f"{result.wall_time_s:.0f} s wall", file=sys.stderr)
    report.write_report(ok, out / "tables", jobs=args.jobs)
    return 0 if not result.failed else 3


def _run_json(argv: Sequence[str]) -> dict:
    done = subprocess.run(list(argv), capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise RuntimeError(f"{argv[0]} failed ({done.returncode}): {done.stderr.strip()[-500:]}")
    return json.loads(done.stdout)


def physics_rtf(repetitions: int) -> dict:
    """Median real-time factor of physics + sensor model from the Google Benchmark."""
    report = _run_json([str(paths.binary("navbench_sim_bench")), "--benchmark_format=json",
                        f"--benchmark_repetitions={repetitions}",
                        "--benchmark_report_aggregates_only=true"])
    rtf = {}
    for entry in report["benchmarks"]:
        if entry.get("aggregate_name") != "median" or "rtf" not in entry:
            continue
        for label in ("6v6", "11v11"):
            if label in entry["name"]:
                rtf[label] = round(float(entry["rtf"]), 1)
    return rtf


def lockstep_rtf(repetitions: int, sim_seconds: float) -> float:
    """Median real-time factor of navbench-sim with one echo participant on a real bus."""
    from navbench import session

    rtfs = []
    with tempfile.TemporaryDirectory(prefix="navbench-bench-") as tmp:
        for rep in range(repetitions):
            result = session.run_session(
                Path(tmp) / f"rep{rep}",
                ["--duration-s", str(sim_seconds), "--realism", "realistic"],
                [("echo", _scripted("echo", "--pattern", "idle", "--robots", "6",
                                    "--other-team-robots", "6"))],
            )
            summary = result.sim_summary
            rtfs.append(summary["sim_time_s"] / summary["wall_time_s"])
    return round(statistics.median(rtfs), 1)


def planner_bench() -> dict:
    """Per-cycle planning time of every strategy (Google Benchmark, StrategyCycle): one robot
    among 11 moving robots, and 6 robots planned together (per robot and per team cycle)."""
    report = _run_json([str(paths.binary("navbench_planner_bench")), "--benchmark_format=json",
                        "--benchmark_filter=StrategyCycle"])
    out: dict = {}
    for entry in report["benchmarks"]:
        _, strategy, case = entry["name"].split("/")[:3]
        row = out.setdefault(strategy, {})
        # Wall-clock figures are what a cycle costs; the CPU-clock ones leave out the time
        # the process was preempted, which is what a loaded 2-core machine adds to the p99.
        if case == "1robot":
            row["median_ms"] = round(entry["median_ms"], 4)
            row["p99_ms"] = round(entry["p99_ms"], 4)
            row["cpu_p99_ms"] = round(entry.get("cpu_p99_ms", float("nan")), 4)
        else:
            row["six_robots"] = {"median_ms_per_robot": round(entry["median_ms"], 4),
                                 "p99_ms_per_robot": round(entry["p99_ms"], 4),
                                 "cpu_p99_ms_per_robot": round(entry.get("cpu_p99_ms",
                                                                         float("nan")), 4),
                                 "team_cycle_median_ms": round(entry["cycle_median_ms"], 4)}
    # Same-run baseline: VG, the thesis's reference strategy.
    base = out.get("vg", {}).get("median_ms")
    for row in out.values():
        if base and row.get("median_ms") is not None:
            row["ratio_to_vg_median"] = round(row["median_ms"] / base, 2)
    return out


def cmd_bench(args) -> int:
    if args.what == "analysis":
        return cmd_bench_analysis(args)
    if args.what == "planner":
        result = planner_bench()
        if args.json:
            print(json.dumps(result))
        else:
            print("per-cycle planning time, one robot among 11 moving robots (median / p99), "
                  "and 6 robots planned together (per robot):")
            for name, row in result.items():
                six = row.get("six_robots", {})
                print(f"  {name:9s} {row['median_ms']:8.3f} / {row['p99_ms']:7.3f} ms   "
                      f"6 robots: {six.get('median_ms_per_robot', float('nan')):.3f} / "
                      f"{six.get('p99_ms_per_robot', float('nan')):.3f} ms")
        return 0
    if args.what != "sim":
        raise ValueError(f"unknown benchmark '{args.what}' (available: sim, planner, analysis)")
    _enter_bus(args)
    args.repetitions = args.repetitions or 5
    physics = physics_rtf(args.repetitions)
    lockstep = {"6v6": lockstep_rtf(args.repetitions, args.sim_seconds)}
    result = {
        "physics_rtf": {k: physics[k] for k in ("6v6", "11v11") if k in physics},
        "lockstep_rtf": lockstep,
        # same-run baseline: the lockstep run on a real bus against physics alone
        "baseline": {
            "lockstep_over_physics_6v6": round(lockstep["6v6"] / physics["6v6"], 3)
            if physics.get("6v6") else None,
        },
        "repetitions": args.repetitions,
        "statistic": "median",
    }
    if args.json:
        print(json.dumps(result))
    else:
        print(f"physics + sensor, real-time factor (median of {args.repetitions}):")
        for k, v in result["physics_rtf"].items():
            print(f"  {k:6s} {v:8.1f}x")
        print(f"lockstep node + echo participant on an isolated bus, 6v6: "
              f"{lockstep['6v6']:.1f}x ({result['baseline']['lockstep_over_physics_6v6']} of "
              "physics alone)")
    return 0


def cmd_bench_analysis(args) -> int:
    from navbench import bench

    tasks = args.tasks if args.tasks else 600
    repetitions = args.repetitions if args.repetitions else 3
    result = bench.bench_analysis(tasks=tasks, repetitions=repetitions,
                                  runs=max(1, min(21, tasks // 100)), jobs=args.jobs)
    if args.json:
        print(json.dumps(result))
    else:
        print(f"analysis pipeline (read, segment, metrics, tables) on {result['tasks']} "
              f"synthetic tasks, {result['log_mb']} MB, {result['events']} events; median of "
              f"{result['repetitions']}: {result['wall_s']} s = {result['events_per_s']} "
              f"events/s, {result['mb_per_s']} MB/s, {result['tasks_per_s']} tasks/s")
    return 0


def cmd_tables(args) -> int:
    from navbench import report, tables

    out = _out_dir(args, "tables")
    built = report.build(args.runs, out, baseline=args.baseline, seed=args.seed, jobs=args.jobs,
                         progress=not args.json, figures=False)
    if args.json:
        print(tables.to_json(built.tables, {"accounting": built.accounting}))
        return 0
    print(report.markdown(built))
    print(f"tables written to {out} (CSV, Markdown, LaTeX; tasks.csv)")
    return 0


def cmd_plot(args) -> int:
    from navbench import plots, report

    # report.analyse discovers the runs once and finds navbench-traj, as `tables` does.
    found, analysis = report.analyse(args.runs, jobs=args.jobs, progress=True)
    out = Path(args.out) if args.out else _out_dir(args, "plots")
    written = plots.write_all(analysis, found, out, task=args.task)
    print(f"{len(written)} figure files written to {out}")
    return 0


def cmd_calibrate_delay(args) -> int:
    from navbench import calibrate, logs, session

    _enter_bus(args)
    out = _out_dir(args, "calibrate-delay")
    half = args.half_period_s
    session_result = session.run_session(
        out,
        ["--realism", args.realism, "--seed", str(args.seed),
         "--actuation-delay-s", str(args.actuation_delay_s)],
        [("square-wave", _scripted("square-wave", "--pattern", "square-wave", "--speed",
                                   str(args.speed), "--half-period-s", str(half),
                                   "--repetitions", str(args.repetitions)))],
        timeout_s=300,
    )
    log = logs.read_log(session_result.log_path, ["VISION", "COMMANDS_BLUE"])
    cmd = logs.commands(log)
    vis = logs.vision_robots(log)
    result = calibrate.square_wave_delays(cmd[cmd["id"] == 0], vis[(vis["team"] == 0) &
                                                                  (vis["id"] == 0)], half)
    if len(result.delays_s) != args.repetitions:
        raise RuntimeError(f"found {len(result.delays_s)} repetitions in the log, expected "
                           f"{args.repetitions} ({session_result.log_path})")
    report = {"delay_mean_s": round(result.mean_s, 4), "delay_std_s": round(result.std_s, 4),
              "repetitions": len(result.delays_s)}
    if args.json:
        print(json.dumps(report))
    else:
        print(f"loop delay (command -> vision speed peak) over {report['repetitions']} "
              f"repetitions: {report['delay_mean_s']:.4f} s +- {report['delay_std_s']:.4f} s "
              f"(thesis: 0.082 s)\nlog: {session_result.log_path}")
    return 0


def _default_jobs() -> int:
    import os

    return max(1, min(4, os.cpu_count() or 1))


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="navbench", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def add_bus_options(p):
        p.add_argument("--host-bus", action="store_true",
                       help="use the host's LCM bus instead of a private namespace")

    demo = sub.add_parser("demo", help="the demo matrix (7 demo scenarios x VG, TBB, TBBES) "
                                       "on isolated buses, then the tables and figures")
    demo.add_argument("--strategies", default="vg,tbb,tbbes", help="comma-separated strategies")
    demo.add_argument("--seed", type=int, default=1)
    demo.add_argument("--jobs", type=int, default=2, help="runs at a time (default 2)")
    demo.add_argument("--out", help="output directory (default runs/demo-TIMESTAMP)")
    demo.add_argument("--quiet", action="store_true", help="no progress bar")
    demo.set_defaults(func=cmd_demo)

    bench = sub.add_parser("bench", help="benchmarks (sim, planner, analysis)")
    bench.add_argument("what", nargs="?", default="sim",
                       help="what to benchmark: sim (default), planner or analysis")
    bench.add_argument("--json", action="store_true", help="print one JSON object")
    bench.add_argument("--repetitions", type=int, default=None,
                       help="repetitions (median; default 5 for sim, 3 for analysis)")
    bench.add_argument("--tasks", type=int, default=None,
                       help="analysis: synthetic tasks in total (default 600)")
    bench.add_argument("--jobs", type=int, default=_default_jobs(),
                       help="analysis: worker processes reading runs (default: the cores, "
                            "at most 4)")
    bench.add_argument("--sim-seconds", type=float, default=20.0,
                       help="sim time of each lockstep repetition")
    add_bus_options(bench)
    bench.set_defaults(func=cmd_bench)

    def add_runs(p):
        p.add_argument("runs", nargs="+", metavar="RUNS",
                       help="run directories (run.lcmlog + manifest.json), .lcmlog files, or "
                            "directories holding them")
        p.add_argument("--out", help="output directory (default runs/COMMAND-TIMESTAMP)")
        p.add_argument("--jobs", type=int, default=_default_jobs(),
                       help="worker processes reading runs (default: the cores, at most 4)")

    tab = sub.add_parser("tables", help="Tables 1-4 of the thesis from run logs")
    add_runs(tab)
    tab.add_argument("--json", action="store_true", help="print one JSON object")
    tab.add_argument("--baseline", default="vg",
                     help="strategy every other one is tested against (default vg)")
    tab.add_argument("--seed", type=int, default=20240601, help="bootstrap seed")
    tab.set_defaults(func=cmd_tables)

    plot = sub.add_parser("plot", help="the thesis's figures (PNG and SVG) from run logs")
    add_runs(plot)
    plot.add_argument("--task", type=int, default=None,
                      help="task row for the trajectory and heat-map figures (default: the "
                           "first counted task)")
    plot.set_defaults(func=cmd_plot)

    cal = sub.add_parser("calibrate-delay",
                         help="measure the command-to-vision loop delay (thesis fig. 18)")
    cal.add_argument("--json", action="store_true", help="print one JSON object")
    cal.add_argument("--repetitions", type=int, default=30)
    cal.add_argument("--half-period-s", type=float, default=0.25)
    cal.add_argument("--speed", type=float, default=1.5, help="full-speed command, m/s")
    cal.add_argument("--realism", default="realistic", choices=["none", "realistic"])
    cal.add_argument("--actuation-delay-s", type=float, default=0.030)
    cal.add_argument("--seed", type=int, default=1)
    cal.add_argument("--out", help="output directory")
    add_bus_options(cal)
    cal.set_defaults(func=cmd_calibrate_delay)

    from navbench import cli_runs, fuzz, scenario_cli, soak

    cli_runs.register(sub)
    fuzz.register(sub)
    soak.register(sub)
    scenario_cli.register(sub)
    return parser


def _show_warning(message, category, filename, lineno, file=None, line=None):
    print(f"navbench: warning: {message}", file=sys.stderr)


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("default")
            warnings.showwarning = _show_warning
            return args.func(args)
    except KeyboardInterrupt:
        print("navbench: interrupted; every process was stopped", file=sys.stderr)
        return 130
    except (bus.IsolationError, bus.ProcessFailure, FileNotFoundError, ValueError,
            RuntimeError, ImportError, OSError) as error:
        print(f"navbench: error: {error}", file=sys.stderr)
        return 1
    except Exception as error:  # noqa: BLE001 - one clear line, never a traceback
        import yaml

        if not isinstance(error, yaml.YAMLError):
            raise
        print(f"navbench: error: {error}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
