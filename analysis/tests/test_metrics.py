"""Every metric on hand-made logs with hand-computed answers."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from logscript import E, G, S
from navbench.analysis import discover, logs, metrics, pipeline, tasks, wire


def analyse(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return pipeline.measure(discover.discover([str(path)])).tasks


def straight_task(
    script,
    task_id=0,
    t0_us=0,
    cycles=5,
    dt_us=100_000,
    speed=1.0,
    y_offsets=(0.0,),
    estimate_errors=(0.0,),
    finish=True,
):
    """Robot blue 0 moves along x at `speed` from x = 0; one cycle every dt_us.

    Cycle k plans a straight trajectory from its position, shifted in y by
    y_offsets[k % len]; its time estimate is off by estimate_errors[k % len]."""
    end_us = t0_us + (cycles - 1) * dt_us
    script.event(
        t0_us,
        task_id,
        E.EVENT_START,
        (0.0, 0.0),
        (speed * (end_us - t0_us) * 1e-6, 0.0),
        scenario="hand",
    )
    for k in range(cycles):
        u = t0_us + k * dt_us
        x = speed * (u - t0_us) * 1e-6
        script.truth(u, [(0, 0, x, 0.0, speed, 0.0), (1, 4, 3.0, 3.0, 0.0, 0.0)])
        dy = y_offsets[k % len(y_offsets)]
        plan = [(0.0, x, dy, speed, 0.0), (1.0, x + speed, dy, speed, 0.0)]
        remaining = (end_us - u) * 1e-6
        state = S.STATE_START if k == 0 else S.STATE_PATH_EXECUTION
        script.telemetry(
            u,
            task_id,
            state,
            plan,
            estimated_time_s=remaining + estimate_errors[k % len(estimate_errors)],
            planning_time_us=1000 * (k + 1),
        )
    if finish:
        script.event(
            end_us, task_id, E.EVENT_FINISH, (speed * (end_us - t0_us) * 1e-6, 0.0), scenario="hand"
        )
    return end_us


def test_time_distance_and_speed(script, tmp_path):
    straight_task(script, cycles=11, speed=0.5)  # 1 s, 0.5 m
    row = analyse(script.write(tmp_path / "a.lcmlog")).iloc[0]
    assert row["total_time_s"] == pytest.approx(1.0)
    assert row["distance_m"] == pytest.approx(0.5)
    assert row["avg_speed_mps"] == pytest.approx(0.5)
    assert row["counted"] and row["outcome"] == "finish"
    assert row["states"] == "SP"


def test_rmse_of_position_against_the_previous_cycles_trajectory(script, tmp_path):
    # plan k is 0.03 m (k even) or 0.04 m (k odd) off in y; cycles 1..4 are judged against
    # plans 0..3: errors 0.03, 0.04, 0.03, 0.04
    straight_task(script, cycles=5, y_offsets=(0.03, 0.04))
    row = analyse(script.write(tmp_path / "a.lcmlog")).iloc[0]
    assert row["rmse_position_m"] == pytest.approx(math.sqrt((0.03**2 + 0.04**2) / 2), abs=1e-12)


def test_rmse_of_the_time_estimate(script, tmp_path):
    straight_task(script, cycles=4, estimate_errors=(0.1, -0.2, 0.3, 0.0))
    row = analyse(script.write(tmp_path / "a.lcmlog")).iloc[0]
    assert row["rmse_time_s"] == pytest.approx(math.sqrt((0.01 + 0.04 + 0.09 + 0.0) / 4), abs=1e-12)


def test_the_trajectory_is_held_at_its_end_and_interpolated_inside():
    samples = np.array(
        [[0.0, 0.0, 0.0, 0, 0], [1.0, 1.0, 2.0, 0, 0], [0.0, 5.0, 5.0, 0, 0], [0.5, 6.0, 5.0, 0, 0]]
    )
    out = metrics.plan_positions_at(
        samples, np.array([0, 2]), np.array([2, 2]), np.array([0.25, 3.0])
    )
    assert out.ravel().tolist() == pytest.approx([0.25, 0.5, 6.0, 5.0])


def test_a_never_changing_plan_gives_dispersion_about_one(script, tmp_path):
    # 1 m along y = 0.5 mm at 1 m/s, one cycle every 10 ms, each planning the same line
    script.event(0, 0, E.EVENT_START, (0.0005, 0.0005), (1.0005, 0.0005), scenario="hand")
    for k in range(101):
        x = 0.0005 + 0.01 * k
        script.truth(k * 10_000, [(0, 0, x, 0.0005, 1.0, 0.0)])
        script.telemetry(
            k * 10_000,
            0,
            S.STATE_PATH_EXECUTION,
            [(0.0, x, 0.0005, 1, 0), (1.0005 - x, 1.0005, 0.0005, 0, 0)],
        )
    script.event(1_000_000, 0, E.EVENT_FINISH, (1.0005, 0.0005), (1.0005, 0.0005))
    row = analyse(script.write(tmp_path / "a.lcmlog")).iloc[0]
    assert row["distance_m"] == pytest.approx(1.0)
    assert row["dispersion"] == pytest.approx(1.001, abs=1e-9)


def test_changing_paths_give_the_hand_worked_dispersion(script, tmp_path):
    # two Path Execution cycles: the second replans from x = 50 mm; travel 100 mm
    script.event(0, 0, E.EVENT_START, (0.0005, 0.0005), (0.1005, 0.0005), scenario="hand")
    script.truth(0, [(0, 0, 0.0005, 0.0005, 0, 0)])
    script.telemetry(
        0, 0, S.STATE_PATH_EXECUTION, [(0, 0.0005, 0.0005, 0, 0), (1, 0.1005, 0.0005, 0, 0)]
    )
    script.truth(50_000, [(0, 0, 0.0505, 0.0005, 0, 0)])
    script.telemetry(
        50_000, 0, S.STATE_PATH_EXECUTION, [(0, 0.0505, 0.0005, 0, 0), (1, 0.1005, 0.0005, 0, 0)]
    )
    script.truth(100_000, [(0, 0, 0.1005, 0.0005, 0, 0)])
    script.event(100_000, 0, E.EVENT_FINISH, (0.1005, 0.0005), (0.1005, 0.0005))
    row = analyse(script.write(tmp_path / "a.lcmlog")).iloc[0]
    expected = (20 + 19 + 10 * 0.9025 + 20 + 19 + 11 * 0.9025) / 100  # 0.969525
    assert row["dispersion"] == pytest.approx(expected, abs=1e-9)


def test_collisions_and_invasions_are_counted_and_averaged_per_task(script, tmp_path):
    straight_task(script, task_id=0, t0_us=0, cycles=11)  # task 0: 0 .. 1 s
    straight_task(script, task_id=1, t0_us=2_000_000, cycles=11)  # task 1: 2 .. 3 s
    script.game(100_000, G.BOT_CRASH_UNIQUE, (0, 0), victim=(1, 4), crash_speed=1.5)
    script.game(200_000, G.BOT_CRASH_DRAWN, (0, 0), victim=(1, 4), crash_speed=2.0)
    # the measured robot is the victim: still its crash
    script.game(300_000, G.BOT_CRASH_UNIQUE, (1, 4), victim=(0, 0), crash_speed=1.0)
    script.game(400_000, G.DEFENSE_AREA_INVASION, (0, 0), invasion_depth=0.01)
    script.game(500_000, G.DEFENSE_AREA_INVASION, (0, 0), invasion_depth=0.03)
    # another robot's invasion, and a foul between the tasks: nobody's
    script.game(600_000, G.DEFENSE_AREA_INVASION, (1, 4), invasion_depth=0.5)
    script.game(1_500_000, G.BOT_CRASH_UNIQUE, (0, 0), victim=(1, 4), crash_speed=9.0)
    script.game(2_500_000, G.DEFENSE_AREA_INVASION, (0, 0), invasion_depth=0.07)
    table = analyse(script.write(tmp_path / "a.lcmlog")).set_index("task_id")
    assert table.loc[0, "collisions"] == 3
    assert table.loc[0, "mean_crash_speed_mps"] == pytest.approx(1.5)
    assert table.loc[0, "invasions"] == 2
    assert table.loc[0, "mean_invasion_depth_m"] == pytest.approx(0.02)
    assert table.loc[1, "collisions"] == 0 and np.isnan(table.loc[1, "mean_crash_speed_mps"])
    assert table.loc[1, "invasions"] == 1
    assert table.loc[1, "mean_invasion_depth_m"] == pytest.approx(0.07)


def test_halt_cut_and_timeouts_are_flagged_and_not_counted(script, tmp_path):
    straight_task(script, task_id=0, t0_us=0, cycles=3)
    straight_task(script, task_id=1, t0_us=1_000_000, cycles=3, finish=False)
    script.event(1_200_000, 1, E.EVENT_HALT_CUT, scenario="hand")
    straight_task(script, task_id=2, t0_us=2_000_000, cycles=3, finish=False)
    script.event(2_200_000, 2, E.EVENT_TIMEOUT, scenario="hand")
    # telemetry reports HALT inside an otherwise finished task
    straight_task(script, task_id=3, t0_us=3_000_000, cycles=3, finish=False)
    script.telemetry(3_150_000, 3, S.STATE_HALT, [])
    script.event(3_200_000, 3, E.EVENT_FINISH, scenario="hand")
    # an obstacle robot's task is not measured
    script.event(3_300_000, 9, E.EVENT_START, measured=False, robot_id=5)
    table = analyse(script.write(tmp_path / "a.lcmlog")).set_index("task_id")
    assert list(table.index) == [0, 1, 2, 3]
    assert table["outcome"].tolist() == ["finish", "halt_cut", "timeout", "finish"]
    assert table["halt_cut"].tolist() == [False, True, False, True]
    assert table["counted"].tolist() == [True, False, False, False]
    assert table.loc[3, "states"] == "SPHP"  # cycles at 3.0, 3.1, 3.2 s; HALT at 3.15 s


def test_target_changes_give_the_table1_quantities(script, tmp_path):
    script.event(0, 0, E.EVENT_START, (0.0, 0.0), (2.0, 0.0), scenario="hand")
    script.truth(0, [(0, 0, 0.0, 0.0, 0, 0)])
    # at 0.5 s the robot is at x = 1.5 (75 % of the way) and the target moves to (1.5, 1)
    script.event(500_000, 0, E.EVENT_TARGET_CHANGE, (1.5, 0.0), (1.5, 1.0), target_index=1)
    # at 0.7 s at (1.5, 0.5): target moves to (1.5, 3)
    script.event(700_000, 0, E.EVENT_TARGET_CHANGE, (1.5, 0.5), (1.5, 3.0), target_index=2)
    script.truth(1_000_000, [(0, 0, 1.5, 3.0, 0, 0)])
    script.event(1_000_000, 0, E.EVENT_FINISH, (1.5, 3.0), (1.5, 3.0))
    task = analyse(script.write(tmp_path / "a.lcmlog")).iloc[0]
    assert task["n_target_changes"] == 2
    assert (task["target_x"], task["target_y"]) == (1.5, 3.0)
    q = metrics.table1_quantities(task)
    assert q["total_time_s"] == pytest.approx([1.0])
    assert q["change_to_finish_s"] == pytest.approx([0.3])
    assert q["completion_at_change"] == pytest.approx([0.75, 0.5])
    assert q["distance_at_start_m"] == pytest.approx([2.0])
    assert q["distance_leaving_change_m"] == pytest.approx([1.0, 2.5])
    assert q["time_to_first_change_s"] == pytest.approx([0.5])
    assert q["time_between_changes_s"] == pytest.approx([0.2])
    assert q["number_of_changes"] == [2.0]


def test_strategy_and_scenario_come_from_the_manifest_or_the_log(script, tmp_path):
    straight_task(script, cycles=3)
    log = script.write(tmp_path / "x.lcmlog")
    assert analyse(log).iloc[0][["strategy", "scenario"]].tolist() == ["tbb", "hand"]
    run = tmp_path / "r1"
    run.mkdir()
    log.rename(run / "run.lcmlog")
    (run / "manifest.json").write_text('{"strategy": "VG", "scenario": "simple-s1"}')
    assert analyse(run).iloc[0][["strategy", "scenario", "run"]].tolist() == [
        "VG",
        "simple-s1",
        "r1",
    ]


def test_a_log_without_tasks_is_a_clear_error(script, tmp_path):
    script.truth(0, [(0, 0, 0.0, 0.0, 0, 0)])
    with pytest.raises(tasks.NoTasksError, match="no measured navigation task"):
        analyse(script.write(tmp_path / "a.lcmlog"))


def test_a_truncated_log_gives_the_tasks_before_the_cut_and_a_warning(script, tmp_path):
    straight_task(script, task_id=0, t0_us=0, cycles=5)
    straight_task(script, task_id=1, t0_us=1_000_000, cycles=5)
    path = script.write(tmp_path / "a.lcmlog")
    data = path.read_bytes()
    path.write_bytes(data[: len(data) - 30])  # inside task 1's FINISH event
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = pipeline.measure(discover.discover([str(path)]))
    table = result.tasks.set_index("task_id")
    assert table.loc[0, "counted"] and table.loc[1, "outcome"] == "open"
    assert not table.loc[1, "counted"]
    assert any("truncated" in str(w.message) for w in caught)
    assert any("truncated" in p for p in result.problems)


def test_planning_time_statistics():
    s = metrics.planning_summary(np.array([1000, 2000, 3000, 4000]))
    assert s["cycles"] == 4
    assert s["mean_ms"] == pytest.approx(2.5)
    assert s["median_ms"] == pytest.approx(2.5)
    assert s["std_ms"] == pytest.approx(np.std([1, 2, 3, 4], ddof=1))
    assert s["max_ms"] == pytest.approx(4.0)


def test_fast_decoders_match_lcm_gen(script, tmp_path):
    assert wire.FAST_TELEMETRY and wire.FAST_TRUTH
    straight_task(script, cycles=3, y_offsets=(0.25,))
    frames = logs.read_frames(script.write(tmp_path / "a.lcmlog"))
    slow = logs.read_log(tmp_path / "a.lcmlog")
    robots = [robot for batch in slow.channel("NAV_TELEMETRY") for robot in batch.robots]
    assert len(robots) == len(frames.telemetry) > 0
    for row, msg in zip(frames.telemetry.itertuples(), robots):
        assert [getattr(row, c) for c in wire.TELEMETRY_COLUMNS] == [
            getattr(msg, c) for c in wire.TELEMETRY_COLUMNS
        ]
        got = frames.samples[row.sample_start : row.sample_start + row.num_samples]
        assert got.tolist() == [[s.t, s.x, s.y, s.vx, s.vy] for s in msg.samples]
    assert frames.truth["x"].tolist() == [r.x for m in slow.channel("SIM_TRUTH") for r in m.robots]


def test_a_run_without_tasks_among_others_is_skipped_with_a_warning(script, tmp_path):
    straight_task(script, cycles=3)
    good = script.write(tmp_path / "good.lcmlog")
    with bench_writer(tmp_path / "empty.lcmlog") as log:
        log.write(0, "SIM_TRUTH", truth_only())
    with pytest.warns(UserWarning, match="no measured navigation task.*run skipped"):
        result = pipeline.measure(discover.discover([str(good), str(tmp_path / "empty.lcmlog")]))
    assert len(result.tasks) == 1 and result.runs == 2


def bench_writer(path):
    from navbench.analysis import synthetic

    return synthetic.LogWriter(path)


def truth_only():
    from navbench.analysis import synthetic

    return synthetic.truth_msg(0, [(0, 0, 0.0, 0.0, 0.0, 0.0)])


def test_read_frames_counts_what_it_skips(script, tmp_path):
    from navbench.analysis import synthetic

    straight_task(script, cycles=2)
    script.add(5, "LCM_SELF_TEST", _Raw(b"lcm self test"))
    script.add(6, "VISION", _Raw(b"\x00" * 16))
    script.add(7, "SIM_TRUTH", synthetic.referee_msg(7))  # right channel, wrong type
    script.add(8, "REFEREE", synthetic.referee_msg(8))
    script.add(9, "REFEREE", synthetic.referee_msg(9))  # unchanged state: not a new row
    script.add(10, "REFEREE", synthetic.referee_msg(10, game_state=0))
    frames = logs.read_frames(script.write(tmp_path / "a.lcmlog"))
    assert frames.skipped == {
        "ignored:LCM_SELF_TEST": 1,
        "unused:VISION": 1,
        "wrong type:SIM_TRUTH": 1,
    }
    assert frames.referee["utime"].tolist() == [8, 10]
    assert frames.referee["game_state"].tolist() == [2, 0]
    assert len(frames.truth) == 2 * 2 and len(frames.telemetry) == 2


class _Raw:
    def __init__(self, data):
        self.data = data

    def encode(self):
        return self.data
