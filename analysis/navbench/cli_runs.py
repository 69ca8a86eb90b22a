"""The experiment subcommands of the navbench CLI: run, matrix, replay and spy.

Kept apart from cli.py so that the runner's options live next to each other; cli.py calls
``register`` once. Errors raise; cli.main prints them once.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from navbench import bus, paths

def _enter_bus(args) -> None:
    bus.enter(getattr(args, "host_bus", False))


def cmd_run(args) -> int:
    from navbench import runner

    spec = runner.RunSpec(scenario=Path(args.scenario), strategy=args.strategy, seed=args.seed,
                          out_dir=Path(args.out) if args.out else _default_out(args),
                          params=Path(args.params) if args.params else None,
                          realism=args.realism, deadline_ms=args.deadline_ms,
                          timeout_s=args.timeout_s)
    # Checked on the host side too, so that bad input fails before the re-exec.
    runner.preflight(spec, args.force)
    _enter_bus(args)
    result = runner.run_one(spec, force=args.force)
    if not result.ok:
        print(f"navbench run: FAILED: {result.reason}", file=sys.stderr)
        print(f"navbench run: manifest, log and stderr logs in {spec.out_dir}", file=sys.stderr)
        return 130 if result.manifest.get("interrupted") else 3
    print(json.dumps({"out": str(spec.out_dir), "log": str(spec.out_dir / runner.LOG_NAME),
                      "sim_time_s": result.manifest.get("sim_time_s"),
                      "wall_time_s": result.manifest.get("wall_time_s")}))
    return 0


def _default_out(args) -> Path:
    stamp = time.strftime("%Y%m%d-%H%M%S")
    return paths.repo_root() / "runs" / f"{Path(args.scenario).stem}-{args.strategy}-s{args.seed}-{stamp}"


def cmd_matrix(args) -> int:
    from navbench import matrix

    scenarios = matrix.scenario_paths(args.scenarios.split(","), demo=args.demo)
    strategies = args.strategies.split(",") if args.strategies else _all_strategies()
    seeds = [int(s) for s in args.seeds.split(",")]
    out_root = Path(args.out) if args.out else paths.repo_root() / "runs" / "matrix"
    specs = matrix.specs(scenarios, strategies, seeds, out_root, deadline_ms=args.deadline_ms)
    _strategy_params(specs, args.params)
    _inject_faults(specs, args.fault)
    print(f"navbench matrix: {len(specs)} runs ({len(scenarios)} scenarios x "
          f"{len(strategies)} strategies x {len(seeds)} seeds), "
          f"{'scheduler ' + args.scheduler if args.scheduler else f'{args.jobs} local workers'}"
          f" -> {out_root}", file=sys.stderr)
    result = matrix.run_matrix(specs, jobs=args.jobs, scheduler=args.scheduler,
                               force=args.force, quiet=args.quiet)
    skipped = [r for r in result.results if r.skipped]
    print(f"navbench matrix: {len(result.results) - len(result.failed)} ok "
          f"({len(skipped)} already finished, skipped), {len(result.failed)} failed, "
          f"in {result.wall_time_s:.0f} s", file=sys.stderr)
    for failed in result.failed:
        print(f"  FAILED {failed.spec.key()}: {failed.reason.splitlines()[0] if failed.reason else '?'}"
              f"  ({failed.spec.out_dir})", file=sys.stderr)
    ok_dirs = [r.spec.out_dir for r in result.results if r.ok]
    if ok_dirs and not args.no_tables:
        _tables(ok_dirs, out_root / "tables")
    return 0 if not result.failed else 3


def _strategy_params(specs, items) -> None:
    """--params STRATEGY=FILE: that strategy's parameter YAML for every run of it (e.g. the
    thesis's plain TBB: delay_margin: false, docs/strategies.md)."""
    from navbench import runner

    strategies = {spec.strategy for spec in specs}
    for item in items or []:
        strategy, sep, file = item.partition("=")
        if not sep or strategy not in strategies:
            raise runner.RunError(f"--params '{item}': not STRATEGY=FILE with STRATEGY one of "
                                  f"the matrix's ({', '.join(sorted(strategies))})")
        if not Path(file).is_file():
            raise runner.RunError(f"--params '{item}': parameter file {file} does not exist")
        for spec in specs:
            if spec.strategy == strategy:
                spec.params = Path(file)


def _inject_faults(specs, faults) -> None:
    """--fault KEY=FAULT (testing only, hidden from --help): RunSpec.fault for the run
    whose key (SCENARIO/STRATEGY/seedN) is KEY, so that a test can check that a matrix with
    one failing run completes the others and reports it (docs/reliability.md)."""
    from navbench import runner

    by_key = {spec.key(): spec for spec in specs}
    for item in faults or []:
        key, sep, fault = item.partition("=")
        if not sep or key not in by_key:
            raise runner.RunError(f"--fault '{item}': not KEY=FAULT with KEY one of the "
                                  f"runs ({', '.join(by_key)})")
        runner.parse_fault(fault)
        by_key[key].fault = fault


def _tables(run_dirs, out_dir: Path) -> None:
    """The analysis tables and plots of the finished runs (issue 7's package)."""
    from navbench import report

    report.write_report(run_dirs, out_dir)


def _all_strategies():
    from navbench import runner

    return runner.known_strategies()


def cmd_replay(args) -> int:
    from navbench import replay

    _enter_bus(args)
    speed = args.speed if args.speed is not None else 1.0
    result = replay.replay(Path(args.log), speed=speed,
                           record=Path(args.record) if args.record else None,
                           channels=args.channels)
    if result.record:
        total = sum(result.played.values())
        lost = sum(result.missing.values())
        print(f"navbench replay: re-recorded {total - lost} of {total} events into "
              f"{result.record}", file=sys.stderr)
        if lost or result.lost or result.kernel_drops:
            print(f"navbench replay: the re-recording lacks {result.missing or 'nothing'}; "
                  f"the recorder counted {result.lost} message(s) of the player missing and "
                  f"{result.kernel_drops} datagram(s) dropped at its socket: this machine "
                  f"cannot carry --speed {speed}, try a lower one", file=sys.stderr)
            return 3
    return 0


def cmd_spy(args) -> int:
    from navbench import replay

    if args.replay is None and not args.host_bus and not bus.in_private_namespace():
        print("navbench spy: a private bus has nothing on it; pass --replay LOG to play a "
              "log to the spy, or --host-bus to watch the host's bus", file=sys.stderr)
    _enter_bus(args)
    return replay.spy(Path(args.replay) if args.replay else None, speed=args.speed)


def register(sub) -> None:
    def add_bus_options(p):
        p.add_argument("--host-bus", action="store_true",
                       help="use the host's LCM bus instead of a private namespace")

    run = sub.add_parser("run", help="one experiment on an isolated bus: log + manifest in --out")
    run.add_argument("--scenario", required=True, help="scenario YAML file")
    run.add_argument("--strategy", required=True, help="navigation strategy (vg, tbb, tbbes, ...)")
    run.add_argument("--seed", type=int, default=1)
    run.add_argument("--out", help="run directory (default runs/SCENARIO-STRATEGY-sSEED-TIME)")
    run.add_argument("--params", help="strategy parameter YAML")
    run.add_argument("--realism", choices=["none", "realistic"], help="override the scenario's")
    run.add_argument("--deadline-ms", type=int, default=5000, help="lockstep deadline per frame")
    run.add_argument("--timeout-s", type=float, default=3600.0, help="wall-clock limit")
    run.add_argument("--force", action="store_true", help="rerun a finished run directory")
    add_bus_options(run)
    run.set_defaults(func=cmd_run)

    mx = sub.add_parser("matrix", help="scenarios x strategies x seeds on dask, then the tables")
    mx.add_argument("--scenarios", default=",".join(_thesis_scenarios()),
                    help="comma-separated names (scenarios/NAME.yaml) or paths")
    mx.add_argument("--demo", action="store_true", help="use each scenario's demo version")
    mx.add_argument("--strategies", default="", help="comma-separated (default: all)")
    mx.add_argument("--seeds", default="1", help="comma-separated seeds")
    mx.add_argument("--jobs", type=int, default=2, help="local workers (default 2)")
    mx.add_argument("--scheduler", help="address of an existing dask scheduler")
    mx.add_argument("--out", help="root directory (default runs/matrix)")
    mx.add_argument("--deadline-ms", type=int, default=5000)
    mx.add_argument("--force", action="store_true", help="rerun finished runs")
    mx.add_argument("--quiet", action="store_true", help="no progress bar")
    mx.add_argument("--no-tables", action="store_true", help="skip the analysis at the end")
    mx.add_argument("--params", action="append", metavar="STRATEGY=FILE",
                    help="parameter YAML for every run of STRATEGY (repeatable), e.g. "
                         "tbb=thesis_tbb.yaml with delay_margin: false")
    mx.add_argument("--fault", action="append", metavar="KEY=FAULT", help=argparse.SUPPRESS)
    mx.set_defaults(func=cmd_matrix)

    rp = sub.add_parser("replay", help="replay a log with the real lcm-logplayer")
    rp.add_argument("log")
    rp.add_argument("--speed", type=float, default=None,
                    help="playback speed multiplier of the recording's wall-clock pace "
                         "(default 1)")
    rp.add_argument("--record", help="re-record the replay with navbench-record into this file")
    rp.add_argument("--channels", help="only channels matching this regular expression")
    add_bus_options(rp)
    rp.set_defaults(func=cmd_replay)

    spy = sub.add_parser("spy", help="lcm-spy with the project's Java types")
    spy.add_argument("--replay", metavar="LOG", help="play this log on the spy's bus")
    spy.add_argument("--speed", type=float, default=1.0, help="playback speed of --replay")
    add_bus_options(spy)
    spy.set_defaults(func=cmd_spy)


def _thesis_scenarios():
    from navbench import matrix

    return matrix.THESIS_SCENARIOS
