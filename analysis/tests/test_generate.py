"""The scenario generator: reproducible bytes, Table 1 realised, feasibility."""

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


# Every Table 1 row within 15 % of the thesis's mean, but the completion at a change,
# which the table's own gaps and distances cap (scenarios/README.md, "Where Table 1
# conflicts with itself"); its bound for these gaps is 0.31 (conflicts.completion_bounds).
RATIO_TOL = 0.15
COMPLETION_BELOW = 0.1


def _rows(kind, tasks, seed):
    gen = generate.generate(model.Params(kind=kind, scene=1, tasks=tasks), seed, "moments")
    return {row.key: row for row in realised.stats_rows(yaml.safe_load(files.to_yaml(gen)))}


def test_a_redirected_file_realises_table1_within_15_percent_but_the_completion():
    rows = _rows("redirected", 150, 12)
    for key, row in rows.items():
        assert row.n >= 100, key
        if key == "completion_at_change":
            assert row.mean < COMPLETION_BELOW
        else:
            assert abs(row.ratio - 1.0) <= RATIO_TOL, f"{key}: ratio {row.ratio:.3f}"


def test_simple_files_realise_the_distance_at_start():
    row = _rows("simple", 1000, 11)["start_distance_m"]
    assert abs(row.ratio - 1.0) <= 0.10 and abs(row.std / row.thesis_std - 1.0) <= 0.20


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
