"""`navbench lint`: formatting, lint and size checks of navbench's own code
(devtools/lint.py, docs/conventions.md)."""

from __future__ import annotations

import sys

from navbench import paths


def cmd_lint(args) -> int:
    from navbench.devtools import lint

    steps = args.only.split(",") if args.only else list(lint.STEPS)
    results = lint.lint(
        paths.repo_root(),
        paths.build_dir(),
        fix=args.fix,
        only=steps,
        jobs=args.jobs or lint.environment_jobs(),
    )
    failed = 0
    for result in results:
        status = "ok" if result.ok else f"{len(result.problems)} problem(s)"
        note = f"; {result.note}" if result.note else ""
        print(
            f"navbench lint: {result.name}: {status} ({result.checked} files{note})",
            file=sys.stderr,
        )
        for problem in result.problems[:200]:
            print(f"  {problem}", file=sys.stderr)
        failed += not result.ok
    return 1 if failed else 0


def configure_lint(p) -> None:
    p.add_argument(
        "--fix",
        action="store_true",
        help="let the formatters rewrite the files (clang-format, ruff format, "
        "ruff check --fix); clang-tidy and the size limits are never fixed",
    )
    p.add_argument("--only", help="comma-separated steps: cpp-format, cpp-tidy, python, sizes")
    p.add_argument("--jobs", type=int, help="clang-tidy processes (default NAVBENCH_JOBS or 2)")
    p.set_defaults(func=cmd_lint)


CONFIGURE = {"lint": configure_lint}
