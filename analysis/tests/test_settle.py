"""Approach and settle, overshoot, re-entries and the time-estimate drift, hand-computed
(navbench.analysis.settle)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from navbench.analysis import messages, settle

_T = messages.nbmsg.nav_telemetry_t


def _track(points, step_us=100_000, start_us=0):
    u = start_us + step_us * np.arange(len(points), dtype=np.int64)
    xy = np.asarray(points, dtype=float)
    return u, xy[:, 0], xy[:, 1]


def test_a_clean_arrival_has_no_overshoot_or_reentry():
    # from x = 0 to the goal at x = 1: in tolerance (3 cm) first at 0.4 s, Finish at 0.6 s
    u, x, y = _track([(0.0, 0), (0.5, 0), (0.9, 0), (0.96, 0), (0.98, 0), (0.99, 0), (1.0, 0)])
    out = settle.approach_settle(u, x, y, 0, 600_000, 0, (1.0, 0.0))
    assert out["approach_s"] == pytest.approx(0.4)
    assert out["settle_s"] == pytest.approx(0.2)
    assert out["overshoot_m"] == 0.0
    assert out["reentries"] == 0


def test_overshoot_and_reentries_of_a_robot_that_jitters_around_its_goal():
    # in at 0.2 s (0.98), past the goal to 1.10 (out), back in (1.02), out (0.95), in (1.0)
    u, x, y = _track([(0.0, 0), (0.5, 0), (0.98, 0), (1.10, 0), (1.02, 0), (0.95, 0), (1.0, 0)])
    out = settle.approach_settle(u, x, y, 0, 600_000, 0, (1.0, 0.0))
    assert out["approach_s"] == pytest.approx(0.2)
    assert out["settle_s"] == pytest.approx(0.4)
    assert out["overshoot_m"] == pytest.approx(0.10)
    assert out["reentries"] == 2


def test_the_approach_counts_from_start_but_looks_only_after_the_last_target():
    # the robot passes the last target's position at 0.1 s, before that target is given
    # (0.2 s); approach is from Start (0) to the entry after it (0.5 s); the approach
    # direction is from where the robot was at 0.2 s: (2, 0) towards (1, 0), so 0.95 on
    # the far side is a 5 cm overshoot
    u, x, y = _track([(0.0, 0), (1.0, 0), (2.0, 0), (1.5, 0), (1.2, 0), (1.01, 0), (0.95, 0)])
    out = settle.approach_settle(u, x, y, 0, 600_000, 200_000, (1.0, 0.0))
    assert out["approach_s"] == pytest.approx(0.5)
    assert out["settle_s"] == pytest.approx(0.1)
    assert out["overshoot_m"] == pytest.approx(0.05)
    assert out["reentries"] == 0


def test_never_in_tolerance_gives_nan_times_but_an_overshoot():
    u, x, y = _track([(0.0, 0), (0.5, 0), (0.9, 0)])
    out = settle.approach_settle(u, x, y, 0, 200_000, 0, (1.0, 0.0))
    assert np.isnan(out["approach_s"]) and np.isnan(out["settle_s"])
    assert np.isnan(out["reentries"]) and out["overshoot_m"] == 0.0
    empty = settle.approach_settle(u, x, y, 0, 200_000, 300_000, (1.0, 0.0))
    assert all(np.isnan(v) for v in empty.values())


def test_the_time_estimate_drift_is_what_moved_beyond_the_time_that_passed():
    # cycles 100 ms apart; estimates 1.0 -> 0.9 (kept to: drift 0), 0.9 -> 0.85 (0.05 s
    # later than planned: 0.9 - 0.1 - 0.85 = -0.05), then a new goal (no pair), then
    # 0.5 -> 0.45 (-0.05); the last cycle is a Start, not Path Execution (no pair)
    u = np.array([0, 100_000, 200_000, 300_000, 400_000, 500_000], dtype=np.int64)
    est = np.array([1.0, 0.9, 0.85, 0.5, 0.45, 0.3])
    gx = np.array([1.0, 1.0, 1.0, 2.0, 2.0, 2.0])
    gy = np.zeros(6)
    pe = _T.STATE_PATH_EXECUTION
    state = np.array([_T.STATE_START, pe, pe, _T.STATE_CHANGE_TARGET, pe, _T.STATE_START])
    drift = settle.time_estimate_drift_s(u, est, gx, gy, state)
    np.testing.assert_allclose(drift, [0.0, -0.05, -0.05], atol=1e-12)
    assert len(settle.time_estimate_drift_s(u[:1], est[:1], gx[:1], gy[:1], state[:1])) == 0


def test_with_columns_adds_the_columns_per_task():
    u, x, y = _track([(0.0, 0), (0.5, 0), (0.98, 0), (1.0, 0)])
    truth = pd.DataFrame({"utime": u, "team": 0, "id": 3, "x": x, "y": y})
    pe = _T.STATE_PATH_EXECUTION
    telemetry = pd.DataFrame(
        {
            "utime": u,
            "state": [_T.STATE_START, pe, pe, pe],
            "estimated_time_to_goal": [0.3, 0.2, 0.1, 0.0],
            "goal_x": 1.0,
            "goal_y": 0.0,
        }
    )
    tasks = pd.DataFrame(
        [
            {
                "team": 0,
                "robot_id": 3,
                "start_utime": 0,
                "end_utime": 300_000,
                "change_utimes": [],
                "outcome": "finish",
                "target_x": 1.0,
                "target_y": 0.0,
                "telemetry_rows": np.arange(4),
            },
            {
                "team": 0,
                "robot_id": 3,
                "start_utime": 0,
                "end_utime": 300_000,
                "change_utimes": [],
                "outcome": "timeout",
                "target_x": 1.0,
                "target_y": 0.0,
                "telemetry_rows": np.arange(4),
            },
        ]
    )
    out = settle.with_columns(tasks, truth, telemetry)
    assert out.loc[0, "approach_s"] == pytest.approx(0.2)
    assert out.loc[0, "settle_s"] == pytest.approx(0.1)
    assert out.loc[0, "rmse_time_drift_s"] == pytest.approx(0.0, abs=1e-12)
    # a task that did not finish has no approach/settle split, but its drift
    assert np.isnan(out.loc[1, "approach_s"]) and out.loc[1, "rmse_time_drift_s"] == pytest.approx(
        0.0, abs=1e-12
    )
    assert set(settle.COLUMNS) <= set(out.columns)
