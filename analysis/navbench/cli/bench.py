"""`navbench bench` and `navbench calibrate-delay`: measurements of the suite itself
(docs/performance.md)."""

from __future__ import annotations

import json

from navbench.cli import values
from navbench.cli.common import add_bus_options, default_jobs, enter_bus, out_dir


def _print_planner(result: dict) -> None:
    print(
        "per-cycle planning time, one robot among 11 moving robots (median / p99), "
        "and 6 robots planned together (per robot):"
    )
    for name, row in result.items():
        six = row.get("six_robots", {})
        print(
            f"  {name:9s} {row['median_ms']:8.3f} / {row['p99_ms']:7.3f} ms   "
            f"6 robots: {six.get('median_ms_per_robot', float('nan')):.3f} / "
            f"{six.get('p99_ms_per_robot', float('nan')):.3f} ms"
        )


def _print_sim(result: dict) -> None:
    print(f"physics + sensor, real-time factor (median of {result['repetitions']}):")
    for k, v in result["physics_rtf"].items():
        print(f"  {k:6s} {v:8.1f}x")
    print(
        f"lockstep node + echo participant on an isolated bus, 6v6: "
        f"{result['lockstep_rtf']['6v6']:.1f}x "
        f"({result['baseline']['lockstep_over_physics_6v6']} of physics alone)"
    )


def _print_analysis(result: dict) -> None:
    print(
        f"analysis pipeline (read, segment, metrics, tables) on {result['tasks']} "
        f"synthetic tasks, {result['log_mb']} MB, {result['events']} events; median of "
        f"{result['repetitions']}: {result['wall_s']} s = {result['events_per_s']} "
        f"events/s, {result['mb_per_s']} MB/s, {result['tasks_per_s']} tasks/s"
    )


def _print_e2e(result: dict) -> None:
    print(
        f"one lockstep run ({result['scenario']} x {result['strategy']}, seed {result['seed']}, "
        f"{result['sim_time_s']} s of sim), median of {result['repetitions']}: "
        f"{result['run_factor']}x real time (the simulator's loop alone "
        f"{result['loop_factor']}x), {result['log_mb_per_sim_s']} MB of log per sim second"
    )
    print("CPU per simulated second, ms:")
    for name, ms in sorted(result["cpu_ms_per_sim_s"].items(), key=lambda item: -item[1]):
        print(f"  {name:16s} {ms:8.1f}")


def cmd_bench(args) -> int:
    from navbench.experiments import bench

    if args.what == "analysis":
        tasks = args.tasks if args.tasks else 600
        result = bench.bench_analysis(
            tasks=tasks,
            repetitions=args.repetitions or 3,
            runs=max(1, min(21, tasks // 100)),
            jobs=args.jobs,
        )
        show = _print_analysis
    elif args.what == "planner":
        result, show = bench.bench_planner(), _print_planner
    elif args.what == "e2e":
        enter_bus(args)
        result, show = bench.bench_e2e(args.repetitions or 3), _print_e2e
    elif args.what == "sim":
        enter_bus(args)
        result, show = bench.bench_sim(args.repetitions or 5, args.sim_seconds), _print_sim
    else:
        raise ValueError(
            f"unknown benchmark '{args.what}' (available: sim, planner, analysis, e2e)"
        )
    if args.json:
        print(json.dumps(result))
    else:
        show(result)
    return 0


def cmd_calibrate_delay(args) -> int:
    from navbench.experiments import calibrate

    enter_bus(args)
    result = calibrate.calibrate_delay(
        out_dir(args, "calibrate-delay"),
        args.realism,
        args.seed,
        args.actuation_delay_s,
        args.speed,
        args.half_period_s,
        args.repetitions,
    )
    if args.json:
        print(
            json.dumps(
                {
                    "delay_mean_s": result.delay_mean_s,
                    "delay_std_s": result.delay_std_s,
                    "repetitions": result.repetitions,
                }
            )
        )
    else:
        print(
            f"loop delay (command -> vision speed peak) over {result.repetitions} "
            f"repetitions: {result.delay_mean_s:.4f} s +- {result.delay_std_s:.4f} s "
            f"(thesis: 0.082 s)\nlog: {result.log_path}"
        )
    return 0


def configure_bench(p) -> None:
    p.add_argument(
        "what",
        nargs="?",
        default="sim",
        help="what to benchmark: sim (default), planner, analysis, or e2e (one whole lockstep "
        "run: its real-time factor and each process's CPU per simulated second)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument(
        "--repetitions",
        type=values.count,
        default=None,
        help="repetitions (median; default 5 for sim, 3 for analysis and e2e)",
    )
    p.add_argument(
        "--tasks",
        type=values.count,
        default=None,
        help="analysis: synthetic tasks in total (default 600)",
    )
    p.add_argument(
        "--jobs",
        type=values.count,
        default=default_jobs(),
        help="analysis: worker processes reading runs (default: the cores, at " "most 4)",
    )
    p.add_argument(
        "--sim-seconds",
        type=values.positive,
        default=20.0,
        help="sim time of each lockstep repetition",
    )
    add_bus_options(p)
    p.set_defaults(func=cmd_bench)


def configure_calibrate_delay(p) -> None:
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--repetitions", type=values.count, default=30)
    p.add_argument("--half-period-s", type=values.positive, default=0.25)
    p.add_argument("--speed", type=values.positive, default=1.5, help="full-speed command, m/s")
    p.add_argument("--realism", default="realistic", choices=["none", "realistic"])
    p.add_argument("--actuation-delay-s", type=values.non_negative, default=0.030)
    p.add_argument("--seed", type=values.seed, default=1)
    p.add_argument("--out", help="output directory")
    add_bus_options(p)
    p.set_defaults(func=cmd_calibrate_delay)


CONFIGURE = {"bench": configure_bench, "calibrate-delay": configure_calibrate_delay}
