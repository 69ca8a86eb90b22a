"""The navbench command line: `python -m navbench COMMAND` (also reached through ./navbench,
which runs setup, build, test and fuzz-decoders itself).

The commands come from the registry (cli/registry.py); each command group's module adds
its options. Errors are handled once, here: one clear line and a non-zero exit.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import warnings
from typing import Optional, Sequence

from navbench.cli import registry

# What a command may raise for bad input or a failed precondition; anything else is a bug
# and keeps its traceback.
_EXPECTED = (FileNotFoundError, ValueError, RuntimeError, ImportError, OSError)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="navbench", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for command in registry.COMMANDS:
        if command.shell:
            continue
        configure = importlib.import_module(f"navbench.cli.{command.module}").CONFIGURE
        if command.hidden:
            # add_parser(help=SUPPRESS) would still list the name; without help it is not
            # in the subcommand list at all
            p = sub.add_parser(command.name, description=command.help)
        else:
            p = sub.add_parser(command.name, help=command.help, description=command.help)
        configure[command.name](p)
    return parser


def _show_warning(message, category, filename, lineno, file=None, line=None):
    print(f"navbench: warning: {message}", file=sys.stderr)


def _expected(error: BaseException) -> bool:
    if isinstance(error, _EXPECTED):
        return True
    yaml = sys.modules.get("yaml")  # a scenario or parameter file that is not YAML
    return yaml is not None and isinstance(error, yaml.YAMLError)


def main(argv: Optional[Sequence[str]] = None) -> int:
    args_list = list(sys.argv[1:] if argv is None else argv)
    shell = registry.BY_NAME.get(args_list[0]) if args_list else None
    if shell is not None and shell.shell:
        print(
            f"navbench: error: '{shell.name}' is a command of the ./navbench script "
            f"(./navbench {shell.name})",
            file=sys.stderr,
        )
        return 2
    args = build_parser().parse_args(args_list)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("default")
            warnings.showwarning = _show_warning
            return args.func(args)
    except KeyboardInterrupt:
        print("navbench: interrupted; every process was stopped", file=sys.stderr)
        return 130
    except Exception as error:  # noqa: BLE001 - one clear line, never a traceback
        if not _expected(error):
            raise
        print(f"navbench: error: {error}", file=sys.stderr)
        return 1
