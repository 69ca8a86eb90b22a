"""`navbench tables` and `navbench plot`: the analysis of recorded runs. They need no C++
build (the lower bound is NaN, with a warning, without navbench-traj)."""

from __future__ import annotations

from navbench.cli import values
from navbench.cli.common import default_jobs, out_dir

# command -> the folder under runs/ it writes into without --out (runs/NAME-TIMESTAMP)
OUT_NAMES = {"tables": "tables", "plot": "plots", "compare-thesis": "compare-thesis"}


def cmd_tables(args) -> int:
    from navbench.analysis import report, table_formats, tasks, vision_truth
    from navbench.analysis.progress import Progress

    out = out_dir(args, OUT_NAMES["tables"])
    try:
        built = report.build(
            args.runs,
            out,
            baseline=args.baseline,
            seed=args.seed,
            jobs=args.jobs,
            progress=Progress.for_terminal("navbench tables", args.quiet),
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
    from navbench.analysis.progress import Progress

    progress = Progress.for_terminal("navbench plot", args.quiet)
    # pipeline.analyse discovers the runs once and finds navbench-traj, as `tables` does.
    found, analysis = pipeline.analyse(args.runs, jobs=args.jobs, progress=progress)
    out = out_dir(args, OUT_NAMES["plot"])
    progress.stage(f"figures into {out}")
    written = plots.write_all(analysis, found, out, task=args.task)
    print(f"{len(written)} figure files written to {out}")
    return 0


def cmd_compare_thesis(args) -> int:
    import sys

    from navbench.analysis import pipeline, thesis_report
    from navbench.analysis.progress import Progress

    progress = Progress.for_terminal("navbench compare-thesis", args.quiet)
    _found, analysis = pipeline.analyse(args.runs, jobs=args.jobs, progress=progress)
    comparison = thesis_report.compare(analysis.tasks, args.time_reading, args.seed)
    out = out_dir(args, OUT_NAMES["compare-thesis"])
    written = thesis_report.write(comparison, analysis.tasks, out, args.seed)
    print(thesis_report.to_json(comparison) if args.json else thesis_report.markdown(comparison))
    print(f"compare-thesis: {len(written)} files written to {out}", file=sys.stderr)
    return 0


def _add_runs(parser, out_name: str) -> None:
    parser.add_argument(
        "runs",
        nargs="+",
        metavar="RUNS",
        help="run directories (run.lcmlog + manifest.json), .lcmlog files, or "
        "directories holding them",
    )
    parser.add_argument(
        "--out",
        help=f"output directory (default: runs/{out_name}-TIMESTAMP inside " "the repository)",
    )
    parser.add_argument(
        "--quiet",
        action="store_true",
        help="no progress on stderr (shown only when stderr is a terminal)",
    )
    parser.add_argument(
        "--jobs",
        type=values.count,
        default=default_jobs(),
        help="worker processes reading runs (default: the cores, at most 4)",
    )


def configure_tables(parser) -> None:
    _add_runs(parser, OUT_NAMES["tables"])
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument(
        "--baseline", default="vg", help="strategy every other one is tested against (default vg)"
    )
    parser.add_argument("--seed", type=values.seed, default=20240601, help="bootstrap seed")
    parser.set_defaults(func=cmd_tables)


def configure_plot(parser) -> None:
    _add_runs(parser, OUT_NAMES["plot"])
    parser.add_argument(
        "--task",
        type=int,
        default=None,
        help="task row (0-based, in tasks.csv order) for the trajectory and heat-map "
        "figures (default: of the counted tasks, a redirected one, 1 to 5 target changes, "
        "with the longest start-to-target distance)",
    )
    parser.set_defaults(func=cmd_plot)


def configure_compare_thesis(parser) -> None:
    from navbench.analysis import thesis

    _add_runs(parser, OUT_NAMES["compare-thesis"])
    parser.add_argument(
        "--json", action="store_true", help="print one JSON object per claim, one a line"
    )
    parser.add_argument(
        "--time-reading",
        choices=sorted(thesis.TIME_READINGS),
        default=thesis.DEFAULT_TIME_READING,
        help="Table 3's time column: drift = RMSE of the per-cycle drift of the time "
        "estimate (rmse_time_drift_s, default), remaining = RMSE against the real "
        "remaining time (rmse_time_s); docs/metrics.md",
    )
    parser.add_argument("--seed", type=values.seed, default=20240601, help="bootstrap seed")
    parser.set_defaults(func=cmd_compare_thesis)


CONFIGURE = {
    "tables": configure_tables,
    "plot": configure_plot,
    "compare-thesis": configure_compare_thesis,
}
