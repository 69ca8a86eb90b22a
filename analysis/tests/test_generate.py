"""The scenario generator: reproducible bytes, Table 1 moments, feasibility."""

from __future__ import annotations

import pytest
import yaml
from navbench.scenarios import files, generate, model, realised
from scenario_checks import assert_feasible


def test_same_seed_gives_identical_bytes_and_another_seed_differs():
    params = model.Params(kind="redirected", scene=3, tasks=5)
    first = files.to_yaml(generate.generate(params, 42, "x"))
    again = files.to_yaml(generate.generate(params, 42, "x"))
    other = files.to_yaml(generate.generate(params, 43, "x"))
    assert first == again
    assert first != other
    assert "seed: 42\n" in first


MEAN_TOL = 0.10


STD_TOL = 0.20


def _realised(kind, tasks, seed):
    gen = generate.generate(model.Params(kind=kind, scene=1, tasks=tasks), seed, "moments")
    return {
        label: (n, mean, std, t_mean, t_std)
        for label, n, mean, std, t_mean, t_std in realised.stats_rows(
            yaml.safe_load(files.to_yaml(gen))
        )
    }


def test_realised_moments_are_within_the_stated_tolerance_of_table1():
    rows = _realised("simple", 2000, 11)
    rows.update({k: v for k, v in _realised("redirected", 400, 12).items() if "at Start" not in k})
    checked = 0
    for label, (n, mean, std, t_mean, t_std) in rows.items():
        if mean is None:
            continue  # outcomes of a run (times until Finish), not drawn here
        checked += 1
        assert n >= 400, label
        assert abs(mean - t_mean) <= MEAN_TOL * t_mean, f"{label}: mean {mean:.3f} vs {t_mean}"
        assert abs(std - t_std) <= STD_TOL * t_std, f"{label}: std {std:.3f} vs {t_std}"
    assert checked == 6


@pytest.mark.parametrize("scene", [1, 2, 3])
def test_every_generated_target_is_feasible_over_many_seeds(scene):
    params = model.Params(kind="redirected", scene=scene, tasks=20)
    total = 0
    for seed in range(5):
        doc = yaml.safe_load(files.to_yaml(generate.generate(params, seed, "f")))
        total += assert_feasible(doc, params)
    assert total > 100


def test_marking_needs_a_multiple_of_the_defenders():
    with pytest.raises(ValueError, match="multiple of defenders"):
        generate.generate(model.Params(kind="marking", tasks=10), 1, "m")
