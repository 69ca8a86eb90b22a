"""The committed scenarios: each is what its preset generates, feasible, and loads in C++."""

from __future__ import annotations

import subprocess

import pytest
import yaml
from navbench import paths
from navbench.scenarios import files, presets
from scenario_checks import assert_feasible

SCENARIOS = paths.repo_root() / "scenarios"


@pytest.mark.parametrize("preset", sorted(presets.PRESETS))
def test_committed_scenario_is_what_its_preset_generates(preset):
    committed = (SCENARIOS / f"{preset}.yaml").read_text()
    assert committed == files.generate_preset(preset), (
        f"scenarios/{preset}.yaml differs from its generator; regenerate it with "
        "./navbench scenarios generate --all"
    )


def test_seven_thesis_scenarios_with_100_tasks_each():
    files = sorted((SCENARIOS / "thesis").glob("*.yaml"))
    assert [f.stem for f in files] == sorted(
        ["marking"] + [f"{k}_scene{s}" for k in ("simple", "redirected") for s in (1, 2, 3)]
    )
    for path in files:
        doc = yaml.safe_load(path.read_text())
        if doc["others"] == "marking":
            m = doc["marking"]
            assert len(m["waves"]) * len(m["defenders"]) == 100
        else:
            assert len(doc["measured"][0]["tasks"]) == 100
            kind_redirected = path.stem.startswith("redirected")
            assert all(
                bool(t.get("changes")) == kind_redirected for t in doc["measured"][0]["tasks"]
            )


@pytest.mark.parametrize("preset", sorted(presets.PRESETS))
def test_every_committed_target_is_feasible(preset):
    params = presets.PRESETS[preset][0]
    doc = yaml.safe_load((SCENARIOS / f"{preset}.yaml").read_text())
    assert_feasible(doc, params)


def test_every_committed_scenario_passes_the_cpp_loader():
    coach = paths.build_dir() / "bin" / "navbench-coach"
    if not coach.exists():
        pytest.skip(f"{coach} is not built (the C++ test EveryCommittedScenarioLoads also checks)")
    files = sorted(str(p) for p in SCENARIOS.rglob("*.yaml"))
    result = subprocess.run([str(coach), "--check", *files], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout.count(": ok: ") == len(files)
