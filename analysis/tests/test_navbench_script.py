"""The ./navbench script: it hands every command but setup, build, test and fuzz-decoders
to the Python CLI, never builds for the analysis or for --help, and says nothing about
setup or the build when there is nothing to do."""

from __future__ import annotations

import json
import os
import subprocess

import pytest
from navbench import paths
from navbench.analysis import synthetic

SCRIPT = paths.repo_root() / "navbench"


def _navbench(*args, build_dir=None, timeout=300):
    env = dict(os.environ)
    if build_dir is not None:
        env["NAVBENCH_BUILD_DIR"] = str(build_dir)
    return subprocess.run(
        [str(SCRIPT), *map(str, args)],
        capture_output=True,
        text=True,
        env=env,
        timeout=timeout,
        check=False,
    )


def test_tables_runs_without_a_build_and_builds_nothing(tmp_path):
    empty = tmp_path / "no-build"
    empty.mkdir()
    run = tmp_path / "runs" / "r"
    run.mkdir(parents=True)
    synthetic.write_synthetic_run(run / "run.lcmlog", tasks=2, strategy="vg", obstacles=1)
    done = _navbench(
        "tables", tmp_path / "runs", "--json", "--out", tmp_path / "t", build_dir=empty
    )
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["accounting"]["tasks"] == 2
    assert list(empty.iterdir()) == []  # nothing configured, nothing built
    assert "[navbench]" not in done.stderr


@pytest.mark.parametrize(
    "command", ["run", "demo", "matrix", "tables", "plot", "bench", "replay", "soak", "lint"]
)
def test_help_of_a_command_builds_nothing(tmp_path, command):
    done = _navbench(command, "--help", build_dir=tmp_path, timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith(f"usage: navbench {command}")
    assert list(tmp_path.iterdir()) == []
    assert done.stderr == ""


def test_a_command_that_needs_the_binaries_says_nothing_when_all_is_up_to_date():
    build = paths.build_dir()
    if not (build / "build.ninja").exists():
        pytest.skip(f"{build} is not configured")
    _navbench("bench", "nothing", build_dir=build, timeout=3600)  # up to date after this
    done = _navbench("bench", "nothing", build_dir=build)
    assert done.returncode == 1
    # only the command's own error: no word about setup, the .venv or the build
    assert done.stderr.strip().splitlines() == [
        "navbench: error: unknown benchmark 'nothing' (available: sim, planner, analysis, e2e)"
    ]


def _cmake_calls(tmp_path, *args):
    """The `cmake --build` arguments ./navbench ARGS passes, with cmake replaced by a shim
    that only notes them (the command itself then fails on its bad arguments)."""
    build = paths.build_dir()
    if not (build / "build.ninja").exists():
        pytest.skip(f"{build} is not configured")
    shim = tmp_path / "bin"
    shim.mkdir()
    (shim / "cmake").write_text(f'#!/bin/sh\necho "$*" >> {tmp_path / "calls"}\n')
    (shim / "cmake").chmod(0o755)
    env = dict(os.environ, PATH=f"{shim}:{os.environ['PATH']}", NAVBENCH_BUILD_DIR=str(build))
    subprocess.run([str(SCRIPT), *args], env=env, capture_output=True, timeout=300, check=False)
    return [line.split() for line in (tmp_path / "calls").read_text().splitlines()]


@pytest.mark.parametrize("command", ["demo", "run", "matrix"])
def test_commands_that_run_experiments_build_only_the_run_targets(tmp_path, command):
    (call,) = _cmake_calls(tmp_path, command, "--seed", "not-a-number")
    assert call[:2] == ["--build", str(paths.build_dir())]
    targets = call[call.index("--target") + 1 :]
    assert {"navbench-sim", "navbench-planner", "navbench-record"} <= set(targets)
    assert "navbench_lcmtypes_py" in targets
    assert not [t for t in targets if t.endswith(("_tests", "_bench"))]


@pytest.mark.parametrize("what", [(), ("sim",), ("planner", "--json")])
def test_the_google_benchmarks_build_everything(tmp_path, what):
    (call,) = _cmake_calls(tmp_path, "bench", *what, "--repetitions", "x")
    assert "--target" not in call


@pytest.mark.parametrize("what", ["e2e", "analysis"])
def test_the_other_benchmarks_build_only_the_run_targets(tmp_path, what):
    (call,) = _cmake_calls(tmp_path, "bench", what, "--repetitions", "x")
    assert "navbench-sim" in call[call.index("--target") + 1 :]


def test_an_unknown_command_is_refused_with_the_usage(tmp_path):
    done = _navbench("warp", build_dir=tmp_path, timeout=60)
    assert done.returncode == 1
    assert "unknown command 'warp'" in done.stderr and "Commands:" in done.stderr
    assert list(tmp_path.iterdir()) == []


def test_the_script_caches_the_registry_and_remakes_a_stale_cache():
    """./navbench keeps the usage text and the dispatch table in .venv (one Python per
    command instead of two); a cache older than registry.py is made again."""
    from navbench.cli import registry

    venv = paths.repo_root() / ".venv"
    if not venv.is_dir():
        pytest.skip("no .venv")
    registry_py = paths.repo_root() / "analysis" / "navbench" / "cli" / "registry.py"
    table = venv / ".navbench-dispatch-table"
    table.write_text("tables shell\n")  # wrong, and older than registry.py
    old = registry_py.stat().st_mtime - 60
    os.utime(table, (old, old))
    done = _navbench("tables", "--help", timeout=60)
    assert done.returncode == 0 and done.stdout.startswith("usage: navbench tables")
    want = "".join(f"{c.name} {registry.dispatch(c.name)}\n" for c in registry.COMMANDS)
    assert table.read_text() == want
    assert _navbench("--help", timeout=60).stdout == registry.usage()
    assert (venv / ".navbench-usage").read_text() == registry.usage()
