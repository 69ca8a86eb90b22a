"""`navbench sweep`: one or two parameters swept over the matrix engine, then a tidy CSV
and the time and ratio-to-VG figures (docs/experiments.md, `navbench sweep`). Errors raise;
cli.main prints them once."""

from __future__ import annotations

import sys
from pathlib import Path

from navbench.cli import values
from navbench.cli.experiments import add_matrix_engine_options


def cmd_sweep(args) -> int:
    from navbench import paths
    from navbench.analysis import sweep_report
    from navbench.experiments import matrix, prepare, sweep

    strategies = args.strategies.split(",")
    out = Path(args.out) if args.out else paths.repo_root() / "runs" / "sweep"
    runs_root = Path(args.runs) if args.runs else out / "runs"
    known = prepare.known_strategies()
    unknown = [s for s in strategies if s not in known]
    if unknown:
        raise ValueError(f"unknown strategy '{unknown[0]}' (known: {', '.join(known)})")
    plan = sweep.resolve(args.set, args.tie or [], strategies, known)
    files = matrix.scenario_paths(args.scenarios.split(","), demo=not args.thesis)
    files = sweep.cut_scenarios(files, args.tasks, out)
    seeds = args.seeds
    planned = sweep.plan(plan, files, strategies, seeds, runs_root, deadline_ms=args.deadline_ms)
    points = plan.points()
    print(
        f"navbench sweep: {len(points)} settings of {', '.join(plan.keys)} x "
        f"{len(files)} scenarios x {len(strategies)} strategies x {len(seeds)} seeds = "
        f"{len(planned.specs)} distinct runs, {args.jobs} at a time -> {out}",
        file=sys.stderr,
    )
    result = sweep.run(planned, args.jobs, args.scheduler, args.force, args.quiet)
    skipped = sum(1 for r in result.results if r.skipped)
    print(
        f"navbench sweep: {len(result.results) - len(result.failed)} ok ({skipped} already "
        f"finished, skipped), {len(result.failed)} failed, in {result.wall_time_s:.0f} s",
        file=sys.stderr,
    )
    for failed in result.failed:
        reason = failed.reason.splitlines()[0] if failed.reason else "?"
        print(f"  FAILED {failed.spec.key()}: {reason}  ({failed.spec.out_dir})", file=sys.stderr)
    ok = {r.spec.key(): r.spec for r in result.results if r.ok}
    if not ok:
        raise RuntimeError(f"every run of the sweep failed; see the stderr logs under {runs_root}")
    written = sweep_report.write(planned, ok, out, jobs=args.jobs)
    for path in written:
        print(path)
    return 0 if not result.failed else 3


def configure_sweep(p) -> None:
    p.add_argument(
        "--scenarios",
        default="simple_scene1,redirected_scene1",
        help="comma-separated names (scenarios/demo/NAME.yaml; --thesis: scenarios/thesis) "
        "or paths (default simple_scene1,redirected_scene1)",
    )
    p.add_argument("--thesis", action="store_true", help="the thesis-sized scenarios")
    p.add_argument("--strategies", default="vg,tbb,tbbes", help="comma-separated")
    p.add_argument(
        "--set",
        action="append",
        required=True,
        metavar="KEY=V1,V2,...",
        help="a swept parameter (one or two): sim.KEY (simulator, e.g. "
        "sim.actuation_delay_s, sim.vision.latency_s) or STRATEGY.KEY (that strategy's "
        "planner, e.g. tbbes.delay_s); the grid is every combination",
    )
    p.add_argument(
        "--tie",
        action="append",
        metavar="KEY=V1,V2,...",
        help="a parameter moving with the first --set, one value per value of it (e.g. "
        "tbbes.delay_s following the loop delay)",
    )
    p.add_argument("--tasks", type=values.count, help="only the first N tasks of each scenario")
    p.add_argument("--out", help="output directory (default runs/sweep)")
    p.add_argument("--runs", help="where the runs live (default OUT/runs); sweeps may share")
    add_matrix_engine_options(p)
    p.set_defaults(func=cmd_sweep)


CONFIGURE = {"sweep": configure_sweep}
