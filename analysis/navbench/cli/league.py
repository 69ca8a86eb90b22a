"""The league's protocols (docs/ssl_protocols.md): `navbench serve-ssl` (navbench-sim as an
SSL simulator for a team AI) and `navbench convert` (navbench run logs <-> SSL log files).
Errors raise; cli.main prints them once."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from navbench.cli.common import add_bus_options, out_dir


def cmd_serve_ssl(args) -> int:
    from navbench.experiments import bus, serve_ssl, ssl_run

    scenario = Path(args.scenario) if args.scenario else None
    if scenario is not None and not scenario.is_file():
        raise FileNotFoundError(f"{scenario}: no such scenario file")
    if args.duration_s < 0:
        raise ValueError(f"--duration-s must be >= 0, not {args.duration_s}")
    # A team AI on this machine must reach the gateway: the host's network (with a bus of
    # the run's own), unless this already runs in a private namespace (the tests).
    lcm_url = None if bus.in_private_namespace() else ssl_run.host_network_bus(args, "serve-ssl")
    options = serve_ssl.ServeOptions(
        out=out_dir(args, "serve-ssl"),
        scenario=scenario,
        duration_s=args.duration_s,
        seed=args.seed,
        gateway_sets=tuple(args.set or ()),
        lcm_url=lcm_url,
    )
    code = serve_ssl.serve(options, announce=serve_ssl.stderr_announce)
    print(
        f"navbench serve-ssl: {'done' if code == 0 else 'FAILED'}; log and manifest in "
        f"{options.out} (navbench tables {options.out})",
        file=sys.stderr,
    )
    return code


def cmd_convert(args) -> int:
    from navbench import paths

    source = Path(args.input)
    if source.is_dir():
        source = source / "run.lcmlog"
    if not source.is_file():
        raise FileNotFoundError(f"{source}: no such log")
    argv = [str(paths.binary("navbench-ssl-log")), "--to", args.to, str(source), args.output]
    if args.index:
        argv.append("--index")
    if args.force:
        argv.append("--force")
    for item in args.set or ():
        argv += ["--set", item]
    if args.to == "lcm" and args.absolute_time:
        argv += ["--set", "time.origin=absolute"]
    return subprocess.run(argv, check=False).returncode


def configure_serve_ssl(p) -> None:
    p.add_argument(
        "--scenario",
        help="scenario YAML: the coach places the robots and "
        "issues its tasks (NavbenchTaskList on 224.5.23.2:10050)",
    )
    p.add_argument(
        "--realtime",
        action="store_true",
        help="accepted for clarity: serve-ssl always runs in real time (a team AI cannot "
        "take part in the lockstep)",
    )
    p.add_argument(
        "--duration-s",
        type=float,
        default=0.0,
        help="sim time to run (default 0: until the scenario is done, or Ctrl-C)",
    )
    p.add_argument("--seed", type=int, default=1, help="the sim's seed (vision noise)")
    p.add_argument("--out", help="run directory (default runs/serve-ssl-TIMESTAMP)")
    p.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="a gateway parameter (navbench-ssl-gateway --print-defaults), e.g. "
        "serve.vision_port=10006 (repeatable)",
    )
    add_bus_options(p)
    p.set_defaults(func=cmd_serve_ssl)


def configure_convert(p) -> None:
    p.add_argument(
        "input", help="RUN/run.lcmlog (or RUN) with --to ssl; GAME.log[.gz] with " "--to lcm"
    )
    p.add_argument("--to", required=True, choices=["ssl", "lcm"])
    p.add_argument("output", help="OUT.log[.gz] (--to ssl) or OUT.lcmlog (--to lcm)")
    p.add_argument("--index", action="store_true", help="--to ssl: end with the index")
    p.add_argument("--force", action="store_true", help="overwrite OUTPUT")
    p.add_argument(
        "--absolute-time",
        action="store_true",
        help="--to lcm: take the receive times as sim time (logs written by --to ssl)",
    )
    p.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="a converter parameter (navbench-ssl-log --print-defaults) (repeatable)",
    )
    p.set_defaults(func=cmd_convert)


CONFIGURE = {"serve-ssl": configure_serve_ssl, "convert": configure_convert}
