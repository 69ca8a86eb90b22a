"""The command list lives in cli/registry.py only: the argparse parser, the ./navbench
script's usage text and dispatch, and the README's command table all agree with it."""

from __future__ import annotations

import importlib
import re
import subprocess

import pytest
from navbench import paths
from navbench.cli import main as cli_main
from navbench.cli import registry

ROOT = paths.repo_root()
SCRIPT = ROOT / "navbench"


def _subcommands(parser):
    action = next(a for a in parser._actions if a.dest == "command")
    listed = {choice.dest for choice in action._choices_actions}
    return set(action.choices), listed


def test_every_python_command_has_its_parser_and_nothing_else_does():
    parser = cli_main.build_parser()
    names, listed = _subcommands(parser)
    python = {c.name for c in registry.COMMANDS if not c.shell}
    assert names == python
    assert listed == {c.name for c in registry.COMMANDS if not c.shell and not c.hidden}
    configured = set()
    for module in {c.module for c in registry.COMMANDS if c.module}:
        configured |= set(importlib.import_module(f"navbench.cli.{module}").CONFIGURE)
    assert configured == python


def test_the_help_of_each_command_is_its_registry_line():
    for command in registry.COMMANDS:
        if command.shell:
            continue
        sub = cli_main.build_parser()._subparsers._group_actions[0].choices[command.name]
        assert sub.description == command.help


def test_a_shell_command_given_to_the_python_cli_says_where_it_lives(capsys):
    assert cli_main.main(["build"]) == 2
    assert "'build' is a command of the ./navbench script" in capsys.readouterr().err


def test_the_readme_command_table_is_the_registrys():
    readme = (ROOT / "README.md").read_text()
    found = re.search(r"<!-- commands: begin.*?-->\n(.*?)<!-- commands: end -->", readme, re.S)
    assert found, "README.md lacks the <!-- commands: begin/end --> markers"
    assert found.group(1) == registry.readme_table(), (
        "README.md's command table differs from analysis/navbench/cli/registry.py; "
        "regenerate it with: ./navbench py commands readme-table"
    )


def test_the_scripts_usage_is_the_registrys():
    # the script reads the registry with the system's python3, without the .venv
    done = subprocess.run(
        [str(SCRIPT), "--help"],
        capture_output=True,
        text=True,
        check=True,
        env={"PATH": "/usr/bin:/bin"},
    )
    assert done.stdout == registry.usage()
    for command in registry.visible():
        assert f"  {command.usage_name()}" in done.stdout


def test_the_script_runs_exactly_the_shell_commands_itself():
    text = SCRIPT.read_text()
    body = text[text.index("main() {") :]
    arms = set(re.findall(r"^    ([a-z][a-z-]*)\)", body, re.M))
    assert arms == {c.name for c in registry.COMMANDS if c.shell}


@pytest.mark.parametrize(
    "name,how",
    [
        ("tables", "python"),
        ("plot", "python"),
        ("scenarios", "python"),
        ("demo", "build"),
        ("run", "build"),
        ("matrix", "build"),
        ("calibrate-delay", "build"),
        ("replay", "build"),
        ("test", "shell"),
        ("warp", "unknown"),
    ],
)
def test_dispatch(name, how):
    assert registry.dispatch(name) == how
    done = subprocess.run(
        [str(SCRIPT), "py", "commands", "dispatch", name],
        capture_output=True,
        text=True,
        check=True,
    )
    assert done.stdout.strip() == how
