"""`navbench tables` and `navbench plot`: the analysis of recorded runs. They need no C++
build (the lower bound is NaN, with a warning, without navbench-traj)."""

from __future__ import annotations

from navbench.cli.common import default_jobs, out_dir


def cmd_tables(args) -> int:
    from navbench.analysis import report, table_formats, tasks, vision_truth

    out = out_dir(args, "tables")
    try:
        built = report.build(
            args.runs,
            out,
            baseline=args.baseline,
            seed=args.seed,
            jobs=args.jobs,
            progress=not args.json,
            figures=False,
        )
    except tasks.NoTasksError as error:
        # a converted SSL log: no tasks and no SIM_TRUTH, but its robots' time and speed
        try:
            print(vision_truth.report(args.runs), end="")
        except ValueError:
            raise error from None
        return 0
    if args.json:
        print(table_formats.to_json(built.tables, {"accounting": built.accounting}))
        return 0
    print(report.markdown(built))
    print(f"tables written to {out} (CSV, Markdown, LaTeX; tasks.csv)")
    return 0


def cmd_plot(args) -> int:
    from navbench.analysis import pipeline, plots

    # pipeline.analyse discovers the runs once and finds navbench-traj, as `tables` does.
    found, analysis = pipeline.analyse(args.runs, jobs=args.jobs, progress=True)
    out = out_dir(args, "plots")
    written = plots.write_all(analysis, found, out, task=args.task)
    print(f"{len(written)} figure files written to {out}")
    return 0


def _add_runs(parser) -> None:
    parser.add_argument(
        "runs",
        nargs="+",
        metavar="RUNS",
        help="run directories (run.lcmlog + manifest.json), .lcmlog files, or "
        "directories holding them",
    )
    parser.add_argument("--out", help="output directory (default runs/COMMAND-TIMESTAMP)")
    parser.add_argument(
        "--jobs",
        type=int,
        default=default_jobs(),
        help="worker processes reading runs (default: the cores, at most 4)",
    )


def configure_tables(parser) -> None:
    _add_runs(parser)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument(
        "--baseline", default="vg", help="strategy every other one is tested against (default vg)"
    )
    parser.add_argument("--seed", type=int, default=20240601, help="bootstrap seed")
    parser.set_defaults(func=cmd_tables)


def configure_plot(parser) -> None:
    _add_runs(parser)
    parser.add_argument(
        "--task",
        type=int,
        default=None,
        help="task row for the trajectory and heat-map figures (default: a "
        "redirected task with the longest span)",
    )
    parser.set_defaults(func=cmd_plot)


CONFIGURE = {"tables": configure_tables, "plot": configure_plot}
