"""Table 1 of a scenario file, by hand: the generator's robot, the statistics of
realised.py, the stratified draws, the last change's balance and the conflicts."""

from __future__ import annotations

import math

import numpy as np
import pytest
from navbench.scenarios import conflicts, draws, realised, redirect
from navbench.scenarios.model import Params

# The default robot: 60 Hz frames, a target acts 5 frames after it is issued
# (ceil(0.08 s * 60) = ceil(4.8)), 3 m/s^2 (0.05 m/s per frame), Finish heard 9 frames
# after the rule holds (0.15 s * 60).
F = 1.0 / 60.0


def _doc(*tasks):
    return {
        "robot_limits": {"vmax_mps": 3.0, "accel_mps2": 3.0, "brake_mps2": 3.0},
        "measured": [{"robot": "blue 0", "tasks": list(tasks)}],
    }


def _by_key(doc):
    return {row.key: row for row in realised.stats_rows(doc)}


def test_a_task_already_at_its_target_finishes_after_response_and_latency():
    # frames 0-4: the target is pending; frame 5's step makes it act; frame 6 the rule
    # holds (at the target, still): Finish heard at 6 + 9 = 15 frames.
    rows = _by_key(_doc({"start": [1.0, 1.0], "target": [1.0, 1.0]}))
    assert rows["total_time_s"].mean == pytest.approx(15 * F)
    assert rows["start_distance_m"].mean == 0.0
    assert rows["num_changes"].n == 0 and rows["change_to_finish_s"].mean is None


def test_every_statistic_of_a_hand_played_redirected_task():
    # start (0, 0), target (1, 0). Change 1 at 0.05 s = frame 3, to (0, 0): the robot has
    # not moved yet (it acts from frame 5), so completion 0 and distance 0. From frame 5
    # to 7 it accelerates toward (1, 0): 0.05, 0.1, 0.15 m/s, x = 0.3 / 60 = 0.005 m.
    # Frame 8 acts on (0, 0): wanted -sqrt(6 * 0.005) = -0.173 m/s, braking 0.05 per
    # frame gives 0.1 m/s, x = 0.005 + 0.1 / 60; frame 9: within 3 cm, slower than
    # 0.2 m/s, Finish heard at frame 9 + 9: total 18 frames, last change to Finish 15.
    task = {
        "start": [0.0, 0.0],
        "target": [1.0, 0.0],
        "changes": [{"after_s": 0.05, "completion": 0.0, "target": [0.0, 0.0]}],
    }
    rows = _by_key(_doc(task))
    assert rows["first_change_s"].mean == pytest.approx(3 * F)
    assert rows["between_changes_s"].n == 0
    assert rows["num_changes"].mean == 1.0
    assert rows["completion_at_change"].mean == pytest.approx(0.0)
    assert rows["change_distance_m"].mean == pytest.approx(0.0)
    assert rows["total_time_s"].mean == pytest.approx(18 * F)
    assert rows["change_to_finish_s"].mean == pytest.approx(15 * F)
    assert rows["start_distance_m"].mean == 1.0


def test_completion_and_distance_of_a_second_change_while_moving():
    # Change 1 at frame 3 to (2, 0) (same direction), change 2 0.1 s = 6 frames later
    # (frame 9) to (0, 1). Steps 5-8 accelerate: x = (0.05+0.1+0.15+0.2) / 60 m.
    x = 0.5 / 60.0
    task = {
        "start": [0.0, 0.0],
        "target": [1.0, 0.0],
        "changes": [
            {"after_s": 0.05, "target": [2.0, 0.0]},
            {"after_s": 0.1, "target": [0.0, 1.0]},
        ],
    }
    samples = realised.scenario_samples(_doc(task))
    assert samples["between_changes_s"] == [pytest.approx(6 * F)]
    # change 2 completes the target (2, 0), set at (0, 0), by 1 - (2 - x) / 2
    assert samples["completion_at_change"] == [pytest.approx(0.0), pytest.approx(x / 2.0)]
    assert samples["change_distance_m"][1] == pytest.approx(math.hypot(x, 1.0))
    assert samples["num_changes"] == [2.0]


def test_ratio_is_the_mean_over_the_thesis_mean():
    row = realised.StatsRow("k", "l", "file", 2, 0.5, 0.1, 0.4, 0.2)
    assert row.ratio == pytest.approx(1.25)
    assert realised.StatsRow("k", "l", "file", 0, None, None, 0.4, 0.2).ratio is None


def test_stratified_quantiles_are_the_middles_of_equal_strata():
    u = draws.stratified_quantiles(np.random.default_rng(3), 4)
    assert sorted(u) == [0.125, 0.375, 0.625, 0.875]


def test_quantile_draws_hit_their_medians_and_bounds():
    # a log-normal's median is exp(mu); the frames are the first at or after it
    mu, _ = draws.frame_lognormal_params(0.1, 0.17, F)
    assert draws.frames_at(0.5, 0.1, 0.17, F) == math.ceil(math.exp(mu) / F - 1e-9)
    assert draws.frames_at(1e-9, 0.1, 0.17, F) == 1
    assert draws.bounded_at(0.0, 0.75, 1.25, (0.02, 8.0)) == pytest.approx(0.02)
    assert draws.bounded_at(1.0, 0.75, 1.25, (0.02, 8.0)) == pytest.approx(8.0)
    # negative binomial with mean 23 (numpy's and scipy's parametrisation agree), + 1
    assert draws.change_count_at(1e-12, 24.0, 28.0, 200) == 1
    assert draws.change_count_at(1.0 - 1e-12, 24.0, 28.0, 200) == 200


def test_frame_lognormal_moments_of_a_nearly_fixed_time():
    # sigma -> 0: X = 0.04 s always, played on frame ceil(2.4) = 3
    mean, std = draws.frame_lognormal_moments(math.log(0.04), 1e-6, F)
    assert mean == pytest.approx(3 * F) and std == pytest.approx(0.0, abs=1e-6)


def test_finish_balance_asks_the_next_task_for_what_the_last_overran():
    balance = redirect.FinishBalance()
    assert balance.ask(20) == 20
    balance.settle(20.0, 26)  # 6 frames late
    assert balance.ask(20) == 14
    balance.settle(20.0, None)  # no target found: nothing to carry
    assert balance.ask(3) == 1  # never fewer than one frame


def test_the_timing_identity_and_its_balanced_factor_by_hand():
    # 0.06 + (24 - 1) * 0.10 + 0.35 = 2.71 s against the table's 3.95 s
    assert conflicts.timing_identity_s(scale=1.0) == pytest.approx(2.71)
    g = conflicts.balanced_timing_scale()
    # 2.4 g^2 + 3.85 g - 7.49 = 0: g = (-3.85 + sqrt(3.85^2 + 4 * 2.4 * 7.49)) / 4.8
    assert g == pytest.approx((-3.85 + math.sqrt(3.85**2 + 4 * 2.4 * 7.49)) / 4.8)
    assert conflicts.timing_identity_s(scale=g) / 3.95 == pytest.approx(2.0 - g)


def test_the_completion_bound_is_far_below_the_table():
    bounds = conflicts.completion_bounds(Params(kind="redirected"))
    assert bounds["budget_m"] == pytest.approx(3.0 * 0.10, rel=1e-3)  # vmax * mean gap
    assert bounds["independent"] < bounds["any_pairing"] < 0.89


def test_time_to_cover_a_triangle_move():
    # 0.75 m at 3 m/s^2 both ways never reaches 3 m/s: peak 1.5 m/s after 0.5 s; the
    # first half takes 0.5 s, all of it 1 s, plus the response
    robot = Params().robot_model()
    assert conflicts.time_to_cover_s(robot, 0.75, 0.5) == pytest.approx(0.08 + 0.5)
    assert conflicts.time_to_cover_s(robot, 0.75, 1.0) == pytest.approx(0.08 + 1.0)


def test_the_readme_shows_what_scenarios_conflicts_prints():
    from navbench import paths

    readme = (paths.repo_root() / "scenarios" / "README.md").read_text()
    assert "```\n" + conflicts.report(Params(kind="redirected")) + "\n```" in readme


def test_file_quantiles_have_one_per_gap_and_distances_longest_first():
    params = Params(kind="redirected", tasks=20)
    for q in redirect.file_quantiles(np.random.default_rng(5), params):
        count = draws.change_count_at(
            q.num_changes,
            *(params.resolved_timing_scale() * v for v in params.stat("num_changes")),
            params.max_changes,
        )
        assert len(q.gaps) == count - 1 and len(q.distances) == count
        assert list(q.distances) == sorted(q.distances, reverse=True)


def test_the_last_target_is_finished_within_the_asked_frames_and_no_sooner_than_needed():
    from navbench.scenarios.robot import ModelRun
    from navbench.scenarios.space import Feasibility

    params = Params(kind="redirected")
    run = ModelRun(params.robot_model(), (0.0, 0.0))
    run.issue((0.0, 0.0))
    run.advance_to(10)  # at rest on its target
    target = redirect._last_target(np.random.default_rng(1), run, 40, Feasibility(params), [])
    took = run.frames_to_finish(target)
    assert took <= 40
    # the farthest along its direction: 2 cm further takes longer than asked
    reach = math.hypot(*target)
    ux, uy = target[0] / reach, target[1] / reach
    assert run.frames_to_finish((ux * (reach + 0.02), uy * (reach + 0.02))) > 40
