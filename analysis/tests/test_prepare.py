"""Before a run (experiments/prepare.py): the checks that fail before any process starts,
and the command line of every process, without the binaries (a stand-in build dir)."""

from __future__ import annotations

from pathlib import Path

import pytest
from navbench import paths
from navbench.experiments import prepare
from navbench.experiments.spec import RunSpec, SpecError


@pytest.fixture
def scenario(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("name: s\nseed: 3\n")
    return path


def test_bad_input_fails_before_anything_starts(tmp_path, scenario):
    known = ["vg", "tbb"]
    with pytest.raises(SpecError, match="scenario file .*missing.yaml does not exist"):
        prepare.preflight(RunSpec(tmp_path / "missing.yaml", "vg", 1, tmp_path / "o"), False, known)
    with pytest.raises(SpecError, match=r"unknown strategy 'warp' \(known: vg, tbb\)"):
        prepare.preflight(RunSpec(scenario, "warp", 1, tmp_path / "o"), False, known)
    with pytest.raises(SpecError, match="parameter file nope.yaml does not exist"):
        prepare.preflight(
            RunSpec(scenario, "vg", 1, tmp_path / "o", params=Path("nope.yaml")), False, known
        )
    with pytest.raises(SpecError, match="must be positive"):
        prepare.preflight(RunSpec(scenario, "vg", 1, tmp_path / "o", deadline_ms=0), False, known)
    with pytest.raises(SpecError, match="not ACTION:PROCESS@FRAME"):
        prepare.preflight(RunSpec(scenario, "vg", 1, tmp_path / "o", fault="boom"), False, known)
    for seed in (-1, 2**63, 1.5, True):
        with pytest.raises(SpecError, match=rf"seed {seed!r}: must be a whole number in \[0, "):
            prepare.preflight(RunSpec(scenario, "vg", seed, tmp_path / "o"), False, known)
    assert not (tmp_path / "o").exists()


def test_the_scenario_header_must_be_a_mapping(tmp_path, scenario):
    assert prepare.load_scenario_header(scenario) == {"name": "s", "seed": 3}
    (tmp_path / "list.yaml").write_text("- a\n")
    with pytest.raises(SpecError, match="a scenario is a YAML mapping"):
        prepare.load_scenario_header(tmp_path / "list.yaml")
    (tmp_path / "bad.yaml").write_text("a: [\n")
    with pytest.raises(SpecError, match="not valid YAML"):
        prepare.load_scenario_header(tmp_path / "bad.yaml")


def test_command_lines_carry_the_scenarios_options_and_the_runs_seed(
    tmp_path, monkeypatch, scenario
):
    monkeypatch.setattr(paths, "binary", lambda name: Path("/bin") / name)
    spec = RunSpec(scenario, "tbb", 7, tmp_path / "o", params=Path("p.yaml"), realism="none")
    options = {"division": "A", "vmax": "2.5", "seed": "3", "realism": "realistic"}
    argv = prepare.participant_argv(spec, options)
    assert argv["planner-blue"] == [
        "/bin/navbench-planner",
        "--team",
        "blue",
        "--name",
        "planner-blue",
        "--strategy",
        "tbb",
        "--seed",
        "7",
        "--division",
        "A",
        "--vmax",
        "2.5",
        "--params",
        "p.yaml",
    ]
    assert argv["referee"] == [
        "/bin/navbench-referee",
        "--participant-name",
        "referee",
        "--division",
        "A",
    ]
    assert argv["coach"][-2:] == ["--realism", "none"]
    sim = prepare.sim_args(spec, options)
    # the run's seed drives the vision noise, the spec's realism wins, the coach ends the run
    assert sim == [
        "--division",
        "A",
        "--vmax",
        "2.5",
        "--seed",
        "7",
        "--realism",
        "none",
        "--duration-s",
        "100000",
        "--deadline-ms",
        "5000",
    ]
