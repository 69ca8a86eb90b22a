"""The matrix's spec helpers (experiments/matrix.py) without running anything."""

from __future__ import annotations

from pathlib import Path

import pytest
from navbench import paths
from navbench.experiments import matrix
from navbench.experiments.spec import SpecError


def test_matrix_params_go_to_every_run_of_their_strategy_only(tmp_path):
    specs = matrix.specs([Path("a.yaml"), Path("b.yaml")], ["vg", "tbb"], [1, 2], tmp_path)
    thesis = paths.repo_root() / "planner" / "params" / "tbb_thesis.yaml"
    matrix.strategy_params(specs, [f"tbb={thesis}"])
    assert {(s.strategy, s.params) for s in specs} == {("vg", None), ("tbb", thesis)}
    assert sum(s.params is not None for s in specs) == 4
    with pytest.raises(SpecError, match="one of the matrix's \\(tbb, vg\\)"):
        matrix.strategy_params(specs, [f"ompl={thesis}"])
    with pytest.raises(SpecError, match="not STRATEGY=FILE"):
        matrix.strategy_params(specs, [str(thesis)])
    with pytest.raises(SpecError, match="does not exist"):
        matrix.strategy_params(specs, ["tbb=/nonexistent.yaml"])


def test_a_fault_goes_to_the_run_of_its_key_and_a_bad_one_is_refused(tmp_path):
    specs = matrix.specs([Path("a.yaml")], ["vg", "tbb"], [1], tmp_path)
    matrix.inject_faults(specs, ["a/tbb/seed1=kill:referee@30"])
    assert [(s.key(), s.fault) for s in specs] == [
        ("a/vg/seed1", None),
        ("a/tbb/seed1", "kill:referee@30"),
    ]
    with pytest.raises(SpecError, match="not KEY=FAULT with KEY one of the runs"):
        matrix.inject_faults(specs, ["a/ompl/seed1=kill:referee@30"])
    with pytest.raises(SpecError, match="unknown process 'judge'"):
        matrix.inject_faults(specs, ["a/vg/seed1=kill:judge@30"])


def test_runs_go_to_scenario_strategy_seed_directories(tmp_path):
    specs = matrix.specs([Path("x/simple.yaml")], ["vg"], [1, 7], tmp_path)
    assert [s.out_dir for s in specs] == [
        tmp_path / "simple" / "vg" / "seed1",
        tmp_path / "simple" / "vg" / "seed7",
    ]
    assert matrix.scenario_paths(["marking"], demo=True) == [
        paths.repo_root() / "scenarios" / "demo" / "marking.yaml"
    ]
