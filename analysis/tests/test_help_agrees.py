"""Help texts, README and behaviour agree (issue 17): every file a help text or the README's
command table names exists, the words the README uses for a command are in its --help, the
defaults the help describes are the ones the code uses, and a bad value is refused by the
parser, naming its option, before anything runs."""

from __future__ import annotations

import argparse
import os
import re
import time

import pandas as pd
import pytest
from navbench import paths
from navbench.analysis import plots
from navbench.cli import common, registry, values
from navbench.cli import main as cli_main

ROOT = paths.repo_root()
# a file name with a known extension, perhaps under folders: planner/params/tbb_thesis.yaml
# (the files a command writes, run.lcmlog, manifest.json, tasks.csv, are not in the tree)
FILE = re.compile(r"(?<![\w/.-])((?:[\w.-]+/)*[\w-]+\.(?:yaml|md))\b")
PLACEHOLDER = re.compile(r"[A-Z]{2,}")  # scenarios/thesis/NAME.yaml, DIR/run.lcmlog


def _helps():
    """(command, --help text) of every command of the Python CLI, with its sub-commands."""
    parser = cli_main.build_parser()
    choices = parser._subparsers._group_actions[0].choices
    for name, sub in choices.items():
        yield name, sub.format_help()
        for action in sub._actions:
            if isinstance(action, argparse._SubParsersAction):
                for inner_name, inner in action.choices.items():
                    yield f"{name} {inner_name}", inner.format_help()


def _named_files(text: str):
    return {m for m in FILE.findall(" ".join(text.split())) if not PLACEHOLDER.search(m)}


def _exists(name: str) -> bool:
    if "/" in name:
        return (ROOT / name).exists()
    for _folder, dirs, files in os.walk(ROOT):
        # not the build trees, the .venv, the run outputs
        dirs[:] = [d for d in dirs if not d.startswith((".", "build", "runs"))]
        if name in files:
            return True
    return False


def test_every_file_a_help_text_names_exists():
    named = {(command, f) for command, text in _helps() for f in _named_files(text)}
    assert ("matrix", "planner/params/tbb_thesis.yaml") in named
    missing = sorted((command, f) for command, f in named if not _exists(f))
    assert missing == [], f"help texts name files that do not exist: {missing}"


def test_every_file_the_readme_command_table_names_exists():
    named = _named_files(registry.readme_table())
    assert "docs/metrics.md" in named
    assert sorted(f for f in named if not _exists(f)) == []


@pytest.mark.parametrize(
    "command, words",
    [
        ("demo", ["the demo matrix"]),
        ("matrix", ["planner/params/tbb_thesis.yaml", "--scheduler"]),
        ("replay", ["run directory", "--record", "--host-bus"]),
        ("tables", ["runs/tables-TIMESTAMP", "inside the repository", "--out", "--quiet"]),
        ("plot", ["runs/plots-TIMESTAMP", "inside the repository", "--out", "--quiet"]),
    ],
)
def test_the_readme_row_and_the_help_say_the_same(command, words):
    readme = " ".join((ROOT / "README.md").read_text().split()).replace("`", "")
    text = " ".join(dict(_helps())[command].split())
    row = next(r for r in readme.split("| ./navbench ")[1:] if r.startswith(command))
    for word in words:
        assert word in text, f"{command} --help lacks {word!r}"
        assert word in row, f"README's {command} row lacks {word!r}"


def test_the_quick_start_and_the_demo_help_say_the_same():
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert "runs the demo matrix" in readme
    assert registry.BY_NAME["demo"].help.startswith("the demo matrix")


def test_tables_and_plot_write_into_runs_under_the_repository_without_out():
    args = argparse.Namespace(out=None)
    before = time.strftime("%Y%m%d")
    for name in ("tables", "plots"):
        out = common.out_dir(args, name)
        assert out.parent == ROOT / "runs" and out.name.startswith(f"{name}-{before}")
    assert common.out_dir(argparse.Namespace(out="/tmp/x"), "tables") == paths.Path("/tmp/x")


def _task(counted, changes, start, target):
    return {
        "counted": counted,
        "n_target_changes": changes,
        "start_x": start[0],
        "start_y": start[1],
        "target_x": target[0],
        "target_y": target[1],
    }


def test_the_default_plot_task_is_the_one_the_help_describes():
    # of the counted tasks, a redirected one (1 to 5 target changes) with the longest
    # start-to-target distance
    tasks = pd.DataFrame(
        [
            _task(True, 0, (0, 0), (4, 0)),  # longest, but not redirected
            _task(True, 2, (0, 0), (1, 0)),  # redirected, short
            _task(True, 3, (0, 0), (0, 3)),  # redirected, longest: the one
            _task(False, 1, (0, 0), (3.5, 0)),  # redirected and longer, but not counted
            _task(True, 40, (0, 0), (3.8, 0)),  # marking: per-cycle retargeting
            _task(True, 3, (0, 0), (3, 0)),  # a tie, later
        ]
    )
    assert plots.default_task(tasks) == 2
    # nothing counted: all are candidates; nothing redirected: all of the pool
    assert plots.default_task(tasks.assign(counted=False)) == 3
    assert plots.default_task(tasks.assign(n_target_changes=0)) == 0
    text = " ".join(dict(_helps())["plot"].split())
    assert (
        "of the counted tasks, a redirected one, 1 to 5 target changes, with the longest "
        "start-to-target distance" in text
    )


@pytest.mark.parametrize(
    "argv, option",
    [
        (["run", "--scenario", "s.yaml", "--strategy", "vg", "--seed", "-1"], "--seed"),
        (["run", "--scenario", "s.yaml", "--strategy", "vg", "--seed", "x"], "--seed"),
        (["run", "--scenario", "s.yaml", "--strategy", "vg", "--timeout-s", "nan"], "--timeout-s"),
        (
            ["run", "--scenario", "s.yaml", "--strategy", "vg", "--deadline-ms", "0"],
            "--deadline-ms",
        ),
        (["demo", "--seed", "-1"], "--seed"),
        (["demo", "--jobs", "0"], "--jobs"),
        (["matrix", "--seeds", "1,-2"], "--seeds"),
        (["matrix", "--seeds", "1,,2"], "--seeds"),
        (["matrix", "--jobs", "-3"], "--jobs"),
        (["replay", "x.lcmlog", "--speed", "0"], "--speed"),
        (["tables", "runs", "--jobs", "0"], "--jobs"),
        (["soak", "--minutes", "-5"], "--minutes"),
        (["scenarios", "generate", "--tasks", "0"], "--tasks"),
        (["bench", "sim", "--repetitions", "0"], "--repetitions"),
    ],
)
def test_a_bad_value_is_refused_by_the_parser_with_its_option(argv, option, capsys, tmp_path):
    with pytest.raises(SystemExit) as exit_:
        cli_main.main(argv)
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert f"argument {option}" in err, err


def test_good_values_pass():
    assert values.seeds("1, 2,3") == [1, 2, 3]
    assert values.seed("0") == 0 and values.seed(str(values.MAX_SEED)) == values.MAX_SEED
    with pytest.raises(argparse.ArgumentTypeError):
        values.seed(str(values.MAX_SEED + 1))
    assert values.positive("0.5") == 0.5 and values.non_negative("0") == 0
    assert values.count("1") == 1 and values.non_negative_int("0") == 0
