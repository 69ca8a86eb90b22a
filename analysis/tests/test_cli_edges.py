"""The edges a new user hits (issue 17): replay says what to do next and takes a run
directory; tables and plot show their progress on a terminal, and nothing else."""

from __future__ import annotations

import json
import sys
import warnings

import pytest
from navbench.analysis import synthetic
from navbench.cli.main import main
from navbench.experiments import bus, replay


@pytest.fixture
def run_dir(tmp_path):
    run = tmp_path / "runs" / "simple-vg"
    run.mkdir(parents=True)
    synthetic.write_synthetic_run(run / "run.lcmlog", tasks=4, strategy="vg", obstacles=1, seed=2)
    (run / "manifest.json").write_text(json.dumps({"scenario": "simple", "strategy": "VG"}))
    return run


@pytest.fixture
def played(monkeypatch):
    """replay.replay and the move onto a private bus, recorded instead of done."""
    calls = []
    monkeypatch.setattr(
        replay, "replay", lambda log, **kw: calls.append(log) or replay.ReplayResult(log)
    )
    monkeypatch.setattr("navbench.cli.experiments.enter_bus", lambda args: None)
    return calls


def test_replay_into_an_empty_private_bus_says_what_to_do_next(
    run_dir, played, capsys, monkeypatch
):
    monkeypatch.setattr(bus, "in_private_namespace", lambda: False)
    assert main(["replay", str(run_dir)]) == 0
    assert played == [run_dir / "run.lcmlog"]  # the run directory's log
    err = capsys.readouterr().err
    assert "nothing listens" in err
    for hint in ("--record OUT", "--host-bus", "spy --replay LOG"):
        assert hint in err


@pytest.mark.parametrize("extra", [["--host-bus"], ["--record", "again.lcmlog"]])
def test_replay_with_a_listener_gives_no_hint(run_dir, played, capsys, monkeypatch, extra):
    monkeypatch.setattr(bus, "in_private_namespace", lambda: False)
    main(["replay", str(run_dir / "run.lcmlog"), *extra])
    assert "nothing listens" not in capsys.readouterr().err


def test_replay_of_a_directory_without_a_log_names_it(tmp_path, played, capsys):
    assert main(["replay", str(tmp_path)]) == 1
    assert capsys.readouterr().err.strip() == (
        f"navbench: error: {tmp_path}: a directory without run.lcmlog"
    )
    assert main(["replay", str(tmp_path / "none.lcmlog")]) == 1
    assert "no such log or run directory" in capsys.readouterr().err
    assert played == []


def _tables(run_dir, tmp_path, *extra):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # no navbench-traj: the bound is NaN
        return main(["tables", str(run_dir), "--out", str(tmp_path / "t"), "--jobs", "1", *extra])


def test_tables_shows_its_stages_on_a_terminal(run_dir, tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    assert _tables(run_dir, tmp_path) == 0
    err = capsys.readouterr().err
    assert "navbench tables: reading 1 run(s)" in err
    assert "navbench tables: lower bounds of 4 tasks" in err
    assert "navbench tables: tables of 4 tasks" in err


def test_tables_is_silent_with_quiet_or_off_a_terminal(run_dir, tmp_path, capsys, monkeypatch):
    assert _tables(run_dir, tmp_path) == 0  # capsys: not a terminal
    assert "navbench tables:" not in capsys.readouterr().err
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    assert _tables(run_dir, tmp_path, "--quiet") == 0
    assert "navbench tables:" not in capsys.readouterr().err


def test_plot_shows_its_stages_on_a_terminal(run_dir, tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert main(["plot", str(run_dir), "--out", str(tmp_path / "p"), "--jobs", "1"]) == 0
    err = capsys.readouterr().err
    assert "navbench plot: reading 1 run(s)" in err and "navbench plot: figures into" in err
