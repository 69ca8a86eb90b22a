"""What a run is (experiments/spec.py) and the fault syntax (experiments/faults.py)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from navbench.experiments import faults
from navbench.experiments.spec import PROCESSES, RunSpec, SpecError


def test_a_spec_goes_to_json_and_back_unchanged():
    spec = RunSpec(
        Path("scenarios/e2e/three_tasks.yaml"),
        "tbbes",
        3,
        Path("/tmp/x"),
        params=Path("p.yaml"),
        realism="none",
        fault="kill:coach@9",
        extra_participants=("pacer",),
    )
    again = RunSpec.from_json(json.loads(json.dumps(spec.to_json())))
    assert again == spec
    assert isinstance(again.out_dir, Path) and again.extra_participants == ("pacer",)
    assert RunSpec.from_json(RunSpec(Path("a.yaml"), "vg", 1, Path("o")).to_json()).params is None
    assert spec.key() == "three_tasks/tbbes/seed3"


def test_every_process_of_a_run_has_a_name():
    assert PROCESSES == ("recorder", "planner-blue", "planner-yellow", "referee", "coach", "sim")


def test_faults_parse_and_bad_ones_say_why():
    assert faults.parse_fault(None) is None
    assert faults.parse_fault("kill:planner-blue@120") == faults.Fault("kill", "planner-blue", 120)
    assert faults.parse_fault(" stop:runner@3 ") == faults.Fault("stop", "runner", 3)
    with pytest.raises(SpecError, match="not ACTION:PROCESS@FRAME"):
        faults.parse_fault("pause:sim@3")
    with pytest.raises(SpecError, match="unknown process 'judge' \\(known: recorder,"):
        faults.parse_fault("kill:judge@3")
