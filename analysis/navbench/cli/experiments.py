"""The experiment commands: demo, run, matrix, replay and spy (docs/experiments.md).
Errors raise; cli.main prints them once."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from navbench.cli import values, viewer
from navbench.cli.common import add_bus_options, enter_bus, out_dir


def _first_line(reason: str) -> str:
    return reason.splitlines()[0] if reason else "?"


def cmd_demo(args) -> int:
    """The demo matrix: every scenario in its demo version x VG, TBB, TBBES, each run on its
    own private bus, then the thesis's tables and figures."""
    from navbench.analysis import report
    from navbench.experiments import matrix

    out = out_dir(args, "demo")
    strategies = args.strategies.split(",")
    scenarios = matrix.scenario_paths(matrix.THESIS_SCENARIOS, demo=True)
    specs = matrix.specs(scenarios, strategies, [args.seed], out)
    print(
        f"navbench demo: {len(specs)} lockstep runs ({len(scenarios)} demo scenarios x "
        f"{', '.join(strategies)}), {args.jobs} at a time, each on its own isolated bus "
        f"-> {out}",
        file=sys.stderr,
    )
    result = matrix.run_matrix(specs, jobs=args.jobs, force=True, quiet=args.quiet)
    for failed in result.failed:
        print(
            f"navbench demo: FAILED {failed.spec.key()}: {_first_line(failed.reason)} "
            f"({failed.spec.out_dir})",
            file=sys.stderr,
        )
    ok = [r.spec.out_dir for r in result.results if r.ok]
    if not ok:
        raise RuntimeError("every demo run failed; see the stderr logs under " + str(out))
    sim_s = sum(r.manifest.get("sim_time_s") or 0.0 for r in result.results if r.ok)
    print(
        f"navbench demo: {len(ok)} of {len(specs)} runs ok, {sim_s:.0f} s of sim time in "
        f"{result.wall_time_s:.0f} s wall",
        file=sys.stderr,
    )
    built = report.write_report(ok, out / "tables", jobs=args.jobs, progress=not args.quiet)
    _verdicts(built.tasks, out / "thesis")
    return 0 if not result.failed else 3


def _verdicts(tasks, out: Path) -> None:
    """The demo ends with compare-thesis's verdict list (its files in `out`)."""
    from navbench.analysis import stats, thesis_report

    comparison = thesis_report.compare(tasks)
    thesis_report.write(comparison, tasks, out, stats.SEED)
    print("\n" + thesis_report.verdict_markdown(comparison))
    print(f"\nthesis comparison: {out} (comparison.md, verdicts.jsonl, forest plot)")


def cmd_run(args) -> int:
    from navbench.experiments import prepare, runner, session, ssl_run
    from navbench.experiments.spec import RunSpec

    ssl = (
        ssl_run.endpoints(args.ssl_vision, args.ssl_control, args.ssl_referee).as_dict()
        if args.simulator == "ssl"
        else None
    )
    if ssl is None and (args.ssl_vision or args.ssl_control or args.ssl_referee):
        raise ValueError("--ssl-vision, --ssl-control and --ssl-referee need --simulator ssl")
    spec = RunSpec(
        scenario=Path(args.scenario),
        strategy=args.strategy,
        seed=args.seed,
        out_dir=Path(args.out) if args.out else _default_run_dir(args),
        params=Path(args.params) if args.params else None,
        realism=args.realism,
        deadline_ms=args.deadline_ms,
        timeout_s=args.timeout_s,
        simulator=args.simulator,
        ssl=ssl,
    )
    # Checked on the host side too, so that bad input fails before the re-exec.
    prepare.preflight(spec, args.force)
    if ssl is None:
        # --view: the viewer's socket is made on the host's loopback before the re-exec
        # into the private namespace and inherited through it (cli/viewer.py)
        view_socket = viewer.run_view_socket(args)
        enter_bus(args)
        with viewer.run_view(view_socket, spec):
            result = runner.run_one(spec, force=args.force)
    else:
        result = runner.run_one(spec, force=args.force, lcm_url=ssl_run.host_network_bus(args))
    if not result.ok:
        print(f"navbench run: FAILED: {result.reason}", file=sys.stderr)
        print(f"navbench run: manifest, log and stderr logs in {spec.out_dir}", file=sys.stderr)
        return 130 if result.manifest.get("interrupted") else 3
    print(
        json.dumps(
            {
                "out": str(spec.out_dir),
                "log": str(spec.out_dir / session.LOG_NAME),
                "sim_time_s": result.manifest.get("sim_time_s"),
                "wall_time_s": result.manifest.get("wall_time_s"),
            }
        )
    )
    return 0


def _default_run_dir(args) -> Path:
    from navbench import paths

    stamp = time.strftime("%Y%m%d-%H%M%S")
    name = f"{Path(args.scenario).stem}-{args.strategy}-s{args.seed}-{stamp}"
    return paths.repo_root() / "runs" / name


def cmd_matrix(args) -> int:
    from navbench import paths
    from navbench.analysis import report
    from navbench.experiments import matrix, prepare

    names = args.scenarios.split(",") if args.scenarios else matrix.THESIS_SCENARIOS
    scenarios = matrix.scenario_paths(names, demo=args.demo)
    strategies = args.strategies.split(",") if args.strategies else prepare.known_strategies()
    seeds = args.seeds
    out_root = Path(args.out) if args.out else paths.repo_root() / "runs" / "matrix"
    specs = matrix.specs(scenarios, strategies, seeds, out_root, deadline_ms=args.deadline_ms)
    matrix.strategy_params(specs, args.params)
    matrix.inject_faults(specs, args.fault)
    where = f"scheduler {args.scheduler}" if args.scheduler else f"{args.jobs} local workers"
    print(
        f"navbench matrix: {len(specs)} runs ({len(scenarios)} scenarios x "
        f"{len(strategies)} strategies x {len(seeds)} seeds), {where} -> {out_root}",
        file=sys.stderr,
    )
    result = matrix.run_matrix(
        specs, jobs=args.jobs, scheduler=args.scheduler, force=args.force, quiet=args.quiet
    )
    skipped = [r for r in result.results if r.skipped]
    print(
        f"navbench matrix: {len(result.results) - len(result.failed)} ok "
        f"({len(skipped)} already finished, skipped), {len(result.failed)} failed, "
        f"in {result.wall_time_s:.0f} s",
        file=sys.stderr,
    )
    for failed in result.failed:
        print(
            f"  FAILED {failed.spec.key()}: {_first_line(failed.reason)}"
            f"  ({failed.spec.out_dir})",
            file=sys.stderr,
        )
    ok_dirs = [r.spec.out_dir for r in result.results if r.ok]
    if ok_dirs and not args.no_tables:
        report.write_report(ok_dirs, out_root / "tables", progress=not args.quiet)
    return 0 if not result.failed else 3


def cmd_replay(args) -> int:
    from navbench.experiments import bus, replay

    log = replay.log_of(Path(args.log))
    if args.record is None and not args.host_bus and not bus.in_private_namespace():
        print(
            f"navbench replay: playing {log} into a private bus where nothing listens; to "
            "see it, add --record OUT (re-record it), --host-bus (play it to the host's "
            "bus), or use ./navbench spy --replay LOG (watch it in lcm-spy)",
            file=sys.stderr,
        )
    enter_bus(args)
    speed = args.speed if args.speed is not None else 1.0
    result = replay.replay(
        log,
        speed=speed,
        record=Path(args.record) if args.record else None,
        channels=args.channels,
    )
    if not result.record:
        return 0
    total = sum(result.played.values())
    lost = sum(result.missing.values())
    print(
        f"navbench replay: re-recorded {total - lost} of {total} events into " f"{result.record}",
        file=sys.stderr,
    )
    if lost or result.lost or result.kernel_drops:
        print(
            f"navbench replay: the re-recording lacks {result.missing or 'nothing'}; "
            f"the recorder counted {result.lost} message(s) of the player missing and "
            f"{result.kernel_drops} datagram(s) dropped at its socket: this machine "
            f"cannot carry --speed {speed}, try a lower one",
            file=sys.stderr,
        )
        return 3
    return 0


def cmd_spy(args) -> int:
    from navbench.experiments import bus, replay

    if args.replay is None and not args.host_bus and not bus.in_private_namespace():
        print(
            "navbench spy: a private bus has nothing on it; pass --replay LOG to play a "
            "log to the spy, or --host-bus to watch the host's bus",
            file=sys.stderr,
        )
    enter_bus(args)
    return replay.spy(Path(args.replay) if args.replay else None, speed=args.speed)


def configure_demo(p) -> None:
    p.add_argument("--strategies", default="vg,tbb,tbbes", help="comma-separated strategies")
    p.add_argument("--seed", type=values.seed, default=1)
    p.add_argument("--jobs", type=values.count, default=2, help="runs at a time (default 2)")
    p.add_argument("--out", help="output directory (default runs/demo-TIMESTAMP)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_demo)


def configure_run(p) -> None:
    p.add_argument("--scenario", required=True, help="scenario YAML file")
    p.add_argument("--strategy", required=True, help="navigation strategy (vg, tbb, tbbes, ...)")
    p.add_argument("--seed", type=values.seed, default=1)
    p.add_argument("--out", help="run directory (default runs/SCENARIO-STRATEGY-sSEED-TIME)")
    p.add_argument("--params", help="strategy parameter YAML")
    p.add_argument("--realism", choices=["none", "realistic"], help="override the scenario's")
    p.add_argument(
        "--deadline-ms", type=values.count, default=5000, help="lockstep deadline per frame"
    )
    p.add_argument("--timeout-s", type=values.positive, default=3600.0, help="wall-clock limit")
    p.add_argument("--force", action="store_true", help="rerun a finished run directory")
    p.add_argument("--view", action="store_true", help="watch the run live in the viewer")
    viewer.add_view_options(p)
    p.add_argument(
        "--simulator",
        choices=["navbench", "ssl"],
        default="navbench",
        help="navbench: navbench-sim in lockstep (default); ssl: an external SSL simulator "
        "(grSim, ER-Force) in real time through navbench-ssl-gateway --client",
    )
    p.add_argument(
        "--ssl-vision",
        metavar="ADDR:PORT",
        help="--simulator ssl: its vision (default 224.5.23.2:10020, grSim's; ssl-vision: "
        "224.5.23.2:10006)",
    )
    p.add_argument(
        "--ssl-control",
        metavar="HOST[:PORTS]",
        help="--simulator ssl: its simulation and robot control, HOST (ports 10300, 10301 "
        "blue, 10302 yellow), HOST:P (P, P+1, P+2) or HOST:SIM,BLUE,YELLOW (default "
        "127.0.0.1)",
    )
    p.add_argument(
        "--ssl-referee",
        metavar="ADDR:PORT",
        help="--simulator ssl: the game controller (default 224.5.23.1:10003)",
    )
    add_bus_options(p)
    p.set_defaults(func=cmd_run)


def add_matrix_engine_options(p) -> None:
    """What every command on the matrix engine takes (matrix, sweep): the seeds and how the
    runs are run, each checked before any process starts."""
    p.add_argument("--seeds", type=values.seeds, default=[1], help="comma-separated seeds")
    p.add_argument("--jobs", type=values.count, default=2, help="local workers (default 2)")
    p.add_argument("--scheduler", help="address of an existing dask scheduler")
    p.add_argument("--deadline-ms", type=values.count, default=5000)
    p.add_argument("--force", action="store_true", help="rerun finished runs")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def configure_matrix(p) -> None:
    p.add_argument(
        "--scenarios",
        default="",
        help="comma-separated names (scenarios/thesis/NAME.yaml) or paths (default: the "
        "seven thesis scenarios)",
    )
    p.add_argument("--demo", action="store_true", help="use each scenario's demo version")
    p.add_argument("--strategies", default="", help="comma-separated (default: all)")
    p.add_argument("--out", help="root directory (default runs/matrix)")
    add_matrix_engine_options(p)
    p.add_argument("--no-tables", action="store_true", help="skip the analysis at the end")
    p.add_argument(
        "--params",
        action="append",
        metavar="STRATEGY=FILE",
        help="parameter YAML for every run of STRATEGY (repeatable), e.g. "
        "tbb=planner/params/tbb_thesis.yaml: the thesis's plain TBB (no delay margin)",
    )
    # testing only (matrix.inject_faults)
    p.add_argument("--fault", action="append", metavar="KEY=FAULT", help=argparse.SUPPRESS)
    p.set_defaults(func=cmd_matrix)


def configure_replay(p) -> None:
    p.add_argument("log", metavar="LOG", help="an LCM log, or a run directory (its run.lcmlog)")
    p.add_argument(
        "--speed",
        type=values.positive,
        default=None,
        help="playback speed multiplier of the recording's wall-clock pace " "(default 1)",
    )
    p.add_argument("--record", help="re-record the replay with navbench-record into this file")
    p.add_argument("--channels", help="only channels matching this regular expression")
    add_bus_options(p)
    p.set_defaults(func=cmd_replay)


def configure_spy(p) -> None:
    p.add_argument("--replay", metavar="LOG", help="play this log on the spy's bus")
    p.add_argument("--speed", type=values.positive, default=1.0, help="playback speed of --replay")
    add_bus_options(p)
    p.set_defaults(func=cmd_spy)


CONFIGURE = {
    "demo": configure_demo,
    "run": configure_run,
    "matrix": configure_matrix,
    "replay": configure_replay,
    "spy": configure_spy,
}
