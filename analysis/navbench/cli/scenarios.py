"""`navbench scenarios generate|stats|conflicts`: write scenario files from Table 1, show
the statistics a scenario file realises next to the thesis's, and where the table
conflicts with itself.

    navbench scenarios generate --all            # rewrite scenarios/
    navbench scenarios generate --preset demo/marking --out x.yaml
    navbench scenarios generate --kind redirected --scene 2 --tasks 50 --seed 7 --out my.yaml
    navbench scenarios stats scenarios/thesis/redirected_scene1.yaml
    navbench scenarios conflicts                 # where Table 1 cannot hold at once
"""

from __future__ import annotations

import sys
from pathlib import Path

from navbench.cli import values
from navbench.scenarios.presets import PRESETS


def cmd_generate(args) -> int:
    from navbench import paths
    from navbench.scenarios import files, generate, model

    if args.all:
        root = Path(args.out) if args.out else paths.repo_root() / "scenarios"
        for path in files.write_presets(root):
            print(path)
        return 0
    if args.preset:
        text = files.generate_preset(args.preset)
    else:
        if args.seed is None:
            raise ValueError("--seed is required (or use --preset / --all)")
        params = model.Params(
            kind=args.kind,
            scene=args.scene,
            tasks=args.tasks,
            division=args.division,
            realism=args.realism,
            timing_scale=args.timing_scale,
            heading_spread_rad=args.heading_spread_rad,
        )
        name = args.name or (Path(args.out).stem if args.out else f"{args.kind}_{args.scene}")
        gen = generate.generate(params, args.seed, name, args.description or "")
        command = (
            f"navbench scenarios generate --kind {args.kind} --scene {args.scene} "
            f"--tasks {args.tasks} --seed {args.seed}"
        )
        for flag, value in (
            ("--timing-scale", args.timing_scale),
            ("--heading-spread-rad", args.heading_spread_rad),
        ):
            command += "" if value is None else f" {flag} {value}"
        text = files.to_yaml(gen, command)
    if args.out:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.out).write_text(text)
        print(args.out)
    else:
        sys.stdout.write(text)
    return 0


def format_stats(path: str, doc: dict) -> str:
    from navbench.scenarios import realised

    lines = [
        f"{path}: {doc.get('name', '?')} (seed {doc.get('seed', '?')})",
        f"{'parameter':<52} {'from':>5} {'n':>5}  {'mean':>7} {'std':>7}   "
        f"{'thesis':>7} {'std':>7}  {'ratio':>5}",
    ]
    for row in realised.stats_rows(doc):
        if row.mean is None:
            shown = f"{'-':>5}  {'n/a':>7} {'':>7}"
        else:
            shown = f"{row.n:>5}  {row.mean:>7.3f} {row.std:>7.3f}"
        ratio = "n/a" if row.ratio is None else f"{row.ratio:.2f}"
        lines.append(
            f"{row.label:<52} {row.source:>5} {shown}   {row.thesis_mean:>7.2f} "
            f"{row.thesis_std:>7.2f}  {ratio:>5}"
        )
    lines.append(
        "from: file = read from the file; model = what the generator's robot does with the "
        "file's targets (scenarios/README.md); a run's own values: navbench tables. "
        "ratio = mean / thesis mean; n/a: not in this kind of scenario"
    )
    return "\n".join(lines)


def cmd_stats(args) -> int:
    import yaml

    for path in args.files:
        with open(path) as handle:
            doc = yaml.safe_load(handle)
        if not isinstance(doc, dict):
            raise ValueError(f"{path}: not a scenario (expected a YAML map)")
        print(format_stats(path, doc))
    return 0


def cmd_conflicts(args) -> int:
    from navbench.scenarios import conflicts, model

    print(conflicts.report(model.Params(kind="redirected")))
    return 0


def configure_scenarios(parser) -> None:
    """`scenarios generate|stats|conflicts`."""
    sub = parser.add_subparsers(dest="scenarios_command", required=True, metavar="ACTION")
    gen = sub.add_parser("generate", help="write scenarios drawn from the thesis's Table 1")
    which = gen.add_mutually_exclusive_group()
    which.add_argument(
        "--all",
        action="store_true",
        help="rewrite every committed scenario " "(--out: root dir, default scenarios/)",
    )
    which.add_argument("--preset", choices=sorted(PRESETS), help="one committed scenario by name")
    gen.add_argument("--kind", default="simple", choices=["simple", "redirected", "marking"])
    gen.add_argument("--scene", type=int, default=1, choices=[1, 2, 3])
    gen.add_argument("--tasks", type=values.count, default=100)
    gen.add_argument("--seed", type=values.seed)
    gen.add_argument("--division", default="B", choices=["A", "B"])
    gen.add_argument("--realism", default="realistic", choices=["none", "realistic"])
    gen.add_argument(
        "--timing-scale",
        type=float,
        help="factor on Table 1's four timing rows of redirected tasks (default: the balanced "
        "factor, scenarios/README.md; 1: the table's means)",
    )
    gen.add_argument(
        "--heading-spread-rad",
        type=float,
        help="draw each new target around the robot's direction of motion with this spread "
        "(default: uniform directions)",
    )
    gen.add_argument("--name", help="scenario name (default: the output file's stem)")
    gen.add_argument("--description")
    gen.add_argument("--out", help="output file (default: stdout)")
    gen.set_defaults(func=cmd_generate)
    stats = sub.add_parser("stats", help="realised mean/std of each Table 1 parameter")
    stats.add_argument("files", nargs="+")
    stats.set_defaults(func=cmd_stats)
    clash = sub.add_parser(
        "conflicts", help="where Table 1's means cannot all hold at once, with numbers"
    )
    clash.set_defaults(func=cmd_conflicts)


CONFIGURE = {"scenarios": configure_scenarios}
