"""`navbench tables` and `navbench plot`: the analysis of recorded runs. They need no C++
build (the lower bound is NaN, with a warning, without navbench-traj)."""

from __future__ import annotations

from navbench.cli.common import default_jobs, out_dir


def cmd_tables(args) -> int:
    from navbench.analysis import report, table_formats

    out = out_dir(args, "tables")
    built = report.build(
        args.runs,
        out,
        baseline=args.baseline,
        seed=args.seed,
        jobs=args.jobs,
        progress=not args.json,
        figures=False,
    )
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


def cmd_compare_thesis(args) -> int:
    import sys

    from navbench.analysis import pipeline, thesis_report

    _found, analysis = pipeline.analyse(args.runs, jobs=args.jobs, progress=not args.json)
    comparison = thesis_report.compare(analysis.tasks, args.time_reading, args.seed)
    out = out_dir(args, "compare-thesis")
    written = thesis_report.write(comparison, analysis.tasks, out, args.seed)
    print(thesis_report.to_json(comparison) if args.json else thesis_report.markdown(comparison))
    print(f"compare-thesis: {len(written)} files written to {out}", file=sys.stderr)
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


def configure_compare_thesis(parser) -> None:
    from navbench.analysis import thesis

    _add_runs(parser)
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
    parser.add_argument("--seed", type=int, default=20240601, help="bootstrap seed")
    parser.set_defaults(func=cmd_compare_thesis)


CONFIGURE = {
    "tables": configure_tables,
    "plot": configure_plot,
    "compare-thesis": configure_compare_thesis,
}
