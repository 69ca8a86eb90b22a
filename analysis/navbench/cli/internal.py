"""Commands of the machinery rather than of the science: `bus` (a private LCM bus for a
command, docs/isolation.md), and the hidden `commands` (the registry's texts) and
`run-child` (runner.run_isolated's child)."""

from __future__ import annotations

import argparse


def cmd_bus(args) -> int:
    from navbench.experiments import bus

    command = list(getattr(args, "argv", []))
    if command[:1] == ["--"]:
        command = command[1:]
    if args.action == "check":
        print("private namespaces via: " + " ".join(bus.namespace_prefix()))
        return 0
    if not command:
        raise ValueError(f"bus {args.action}: no command given (bus {args.action} -- CMD...)")
    if args.action == "run":
        bus.run_in_new_namespace(command)
    bus.exec_inside(command)
    return 0  # not reached: both exec


def cmd_commands(args) -> int:
    from navbench.cli import registry

    return registry.main([args.what, *args.name])


def cmd_run_child(args) -> int:
    from navbench.experiments import runner

    return runner.run_child(args.spec_json, args.force)


def configure_bus(p) -> None:
    sub = p.add_subparsers(dest="action", required=True, metavar="ACTION")
    run = sub.add_parser("run", help="make a private namespace and run COMMAND in it")
    run.add_argument("argv", nargs=argparse.REMAINDER, metavar="-- COMMAND")
    # internal: the second half of `run` and of bus.isolated_argv, inside the namespace
    inner = sub.add_parser("exec")  # no help: not listed
    inner.add_argument("argv", nargs=argparse.REMAINDER)
    sub.add_parser("check", help="say whether a private namespace can be made here")
    p.set_defaults(func=cmd_bus)


def configure_commands(p) -> None:
    p.add_argument("what", choices=["usage", "readme-table", "dispatch"])
    p.add_argument("name", nargs="*", help="dispatch: the command")
    p.set_defaults(func=cmd_commands)


def configure_run_child(p) -> None:
    p.add_argument("spec_json", help="the RunSpec as JSON (RunSpec.to_json)")
    p.add_argument("--force", action="store_true", help="rerun a finished run directory")
    p.set_defaults(func=cmd_run_child)


CONFIGURE = {"bus": configure_bus, "commands": configure_commands, "run-child": configure_run_child}
