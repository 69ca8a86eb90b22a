"""The scenario generator: reproducible bytes, Table 1 moments, feasibility, statistics."""

from __future__ import annotations

import math
import subprocess

import pytest
import yaml

from navbench import paths, scenario_cli, scenario_gen as g

SCENARIOS = paths.repo_root() / "scenarios"


def test_same_seed_gives_identical_bytes_and_another_seed_differs():
    params = g.Params(kind="redirected", scene=3, tasks=5)
    first = g.to_yaml(g.generate(params, 42, "x"))
    again = g.to_yaml(g.generate(params, 42, "x"))
    other = g.to_yaml(g.generate(params, 43, "x"))
    assert first == again
    assert first != other
    assert "seed: 42\n" in first


@pytest.mark.parametrize("preset", sorted(g.PRESETS))
def test_committed_scenario_is_what_its_preset_generates(preset):
    committed = (SCENARIOS / f"{preset}.yaml").read_text()
    assert committed == g.generate_preset(preset), (
        f"scenarios/{preset}.yaml differs from its generator; regenerate it with "
        "python -m navbench.scenario_cli generate --all")


def test_seven_thesis_scenarios_with_100_tasks_each():
    files = sorted((SCENARIOS / "thesis").glob("*.yaml"))
    assert [f.stem for f in files] == sorted(
        ["marking"] + [f"{k}_scene{s}" for k in ("simple", "redirected") for s in (1, 2, 3)])
    for path in files:
        doc = yaml.safe_load(path.read_text())
        if doc["others"] == "marking":
            m = doc["marking"]
            assert len(m["waves"]) * len(m["defenders"]) == 100
        else:
            assert len(doc["measured"][0]["tasks"]) == 100
            kind_redirected = path.stem.startswith("redirected")
            assert all(bool(t.get("changes")) == kind_redirected
                       for t in doc["measured"][0]["tasks"])


def test_matched_moment_parameters_are_exact():
    mu, sigma = g.lognormal_params(0.06, 0.12)
    mean = math.exp(mu + sigma**2 / 2)
    std = mean * math.sqrt(math.exp(sigma**2) - 1)
    assert mean == pytest.approx(0.06, rel=1e-12)
    assert std == pytest.approx(0.12, rel=1e-12)
    a, b = g.beta_params(0.89, 0.13)
    assert a / (a + b) == pytest.approx(0.89, rel=1e-12)
    assert math.sqrt(a * b / ((a + b) ** 2 * (a + b + 1))) == pytest.approx(0.13, rel=1e-12)
    n, p = g.negbin_params(23.0, 28.0)
    assert n * (1 - p) / p == pytest.approx(23.0, rel=1e-12)
    assert math.sqrt(n * (1 - p) / p**2) == pytest.approx(28.0, rel=1e-12)
    mu, sigma = g.truncated_lognormal_params(0.75, 1.25, 0.02, 8.0)
    m1, sd = g.truncated_lognormal_moments(mu, sigma, 0.02, 8.0)
    assert float(m1) == pytest.approx(0.75, rel=0.01)
    assert float(sd) == pytest.approx(1.25, rel=0.01)
    with pytest.raises(g.GenerationError, match="no log-normal on"):
        g.truncated_lognormal_params(1.0, 3.0, 0.5, 1.5)  # std larger than the range allows


# Stated tolerance: with these seeds and sample sizes the realised mean is within 10 % and
# the std within 20 % of Table 1. The distances fall a few per cent short of the targets
# because long distances often have no feasible direction on a 9 x 6 m field and are drawn
# again (measured: mean -5 %, std -11 % for the Start distance; -7 %, -13 % after a change).
MEAN_TOL = 0.10
STD_TOL = 0.20


def _realised(kind, tasks, seed):
    gen = g.generate(g.Params(kind=kind, scene=1, tasks=tasks), seed, "moments")
    return {label: (n, mean, std, t_mean, t_std)
            for label, n, mean, std, t_mean, t_std in
            g.stats_rows(yaml.safe_load(g.to_yaml(gen)))}


def test_realised_moments_are_within_the_stated_tolerance_of_table1():
    rows = _realised("simple", 2000, 11)
    rows.update({k: v for k, v in _realised("redirected", 400, 12).items()
                 if "at Start" not in k})
    checked = 0
    for label, (n, mean, std, t_mean, t_std) in rows.items():
        if mean is None:
            continue  # outcomes of a run (times until Finish), not drawn here
        checked += 1
        assert n >= 400, label
        assert abs(mean - t_mean) <= MEAN_TOL * t_mean, f"{label}: mean {mean:.3f} vs {t_mean}"
        assert abs(std - t_std) <= STD_TOL * t_std, f"{label}: std {std:.3f} vs {t_std}"
    assert checked == 6


def _targets(doc):
    for task in doc["measured"][0]["tasks"]:
        yield task["start"], task["target"]
        for change in task.get("changes") or []:
            yield None, change["target"]


def _assert_feasible(doc, params):
    fld = g.Field.by_division(doc["field"]["division"])
    feas = g.Feasibility(params)
    robots = {r["robot"]: tuple(r["at"][:2]) for r in doc["robots"]}
    if doc["others"] == "marking":
        for wave in doc["marking"]["waves"]:
            for q in wave:
                d = -fld.defense_signed_distance("blue", q)
                assert params.risk_inner_m + fld.robot_radius_m <= d <= params.risk_outer_m
                assert feas.in_field(q) and feas.clear_of_defense(q)
        return 0
    obstacles = [q for name, q in robots.items() if name != "blue 0"]
    count = 0
    for start, target in _targets(doc):
        q = tuple(target[:2])
        assert feas.in_field(q), q
        assert feas.clear_of_defense(q), q
        assert all(math.dist(q, o) >= params.robot_clearance_m for o in obstacles), q
        if start is not None:
            d = math.dist(start, q)
            lo, hi = params.start_distance_bounds_m
            assert lo - 1e-3 <= d <= hi + 1e-3
        count += 1
    return count


@pytest.mark.parametrize("preset", sorted(g.PRESETS))
def test_every_committed_target_is_feasible(preset):
    params = g.PRESETS[preset][0]
    doc = yaml.safe_load((SCENARIOS / f"{preset}.yaml").read_text())
    _assert_feasible(doc, params)


@pytest.mark.parametrize("scene", [1, 2, 3])
def test_every_generated_target_is_feasible_over_many_seeds(scene):
    params = g.Params(kind="redirected", scene=scene, tasks=20)
    total = 0
    for seed in range(5):
        total += _assert_feasible(yaml.safe_load(g.to_yaml(g.generate(params, seed, "f"))),
                                  params)
    assert total > 100


def test_every_committed_scenario_passes_the_cpp_loader():
    coach = paths.build_dir() / "bin" / "navbench-coach"
    if not coach.exists():
        pytest.skip(f"{coach} is not built (the C++ test EveryCommittedScenarioLoads also checks)")
    files = sorted(str(p) for p in SCENARIOS.rglob("*.yaml"))
    result = subprocess.run([str(coach), "--check", *files], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout.count(": ok: ") == len(files)


def test_stats_of_a_hand_made_scenario():
    doc = {"measured": [{"tasks": [
        {"start": [0, 0], "target": [3, 4]},
        {"start": [3, 4], "target": [3, 5], "changes": [
            {"after_s": 0.2, "completion": 0.5, "target": [3, 7.5]},  # robot at (3, 4.5)
            {"after_s": 0.4, "completion": 1.0, "target": [0, 7.5]},  # robot at (3, 7.5)
        ]},
    ]}]}
    rows = {label: (n, mean, std) for label, n, mean, std, _, _ in g.stats_rows(doc)}
    assert rows["distance to goal at Start (m)"] == (2, 3.0, pytest.approx(math.sqrt(8)))
    n, mean, std = rows["distance to goal on leaving Change Target (m)"]
    assert (n, mean, std) == (2, 3.0, 0.0)
    assert rows["time to first Change Target (s)"][:2] == (1, 0.2)
    assert rows["time between Change Targets (s)"][:2] == (1, 0.4)
    assert rows["number of Change Targets"][:2] == (1, 2.0)
    assert rows["completion rate toward the goal at Change Target"][1] == pytest.approx(0.75)
    assert rows["total execution time until Finish (s)"] == (0, None, None)


def test_stats_cli_prints_realised_next_to_thesis(capsys):
    path = SCENARIOS / "thesis" / "redirected_scene1.yaml"
    assert scenario_cli.main(["stats", str(path)]) == 0
    out = capsys.readouterr().out
    line = next(x for x in out.splitlines() if x.startswith("time between Change Targets"))
    assert line.split()[-2:] == ["0.10", "0.17"]
    assert "redirected_scene1 (seed 1201)" in out


def test_generate_cli_writes_a_file(tmp_path):
    out = tmp_path / "mine.yaml"
    assert scenario_cli.main(["generate", "--kind", "simple", "--scene", "2", "--tasks", "4",
                              "--seed", "5", "--out", str(out)]) == 0
    doc = yaml.safe_load(out.read_text())
    assert doc["name"] == "mine" and doc["seed"] == 5 and len(doc["robots"]) == 12
    assert scenario_cli.main(["generate", "--kind", "simple"]) == 1  # no seed: clear error


def test_marking_needs_a_multiple_of_the_defenders():
    with pytest.raises(ValueError, match="multiple of defenders"):
        g.generate(g.Params(kind="marking", tasks=10), 1, "m")
