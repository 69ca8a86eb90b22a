"""navbench-planner end to end on a real, private LCM bus: every registered strategy drives
one robot to 20 seeded random targets in an empty field, in lockstep with navbench-sim, and
the recorded log shows that every task finished and no defense area was touched. Also the
node's bad-input handling and the query tool."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from navbench import paths
from navbench.analysis import logs
from navbench.experiments import session

HERE = Path(__file__).resolve().parent
ROBOT_RADIUS_M = 0.09
FIELD_HALF_LENGTH_M = 4.5
DEFENSE_DEPTH_M = 1.0
DEFENSE_HALF_WIDTH_M = 1.0


def strategies():
    out = subprocess.run(
        [str(paths.binary("navbench-planner")), "--list-strategies"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    assert {"vg", "tbb", "tbbes", "tbbes_fb", "ompl"} <= set(out)
    return out


def defense_area_e(x: float, y: float) -> float:
    """Signed distance into the nearer defense area, positive inside (reference.md `e`)."""
    depth_inside = abs(x) - (FIELD_HALF_LENGTH_M - DEFENSE_DEPTH_M)
    width_inside = DEFENSE_HALF_WIDTH_M - abs(y)
    if depth_inside >= 0 and width_inside >= 0:
        return min(depth_inside, width_inside)
    return -math.hypot(max(0.0, -depth_inside), max(0.0, -width_inside))


def delay_margin_bound(strategy):
    """How far the strategy's delay margin can move its plan's end from the goal at a given
    speed, m: TBB's extra stopping distance v*d + v^2/2 (1/(f b) - 1/b) (withDelayMargin, at
    the full speed, which bounds the closing speed), from its --print-defaults; 0 otherwise."""
    text = subprocess.run(
        [str(paths.binary("navbench-planner")), "--strategy", strategy, "--print-defaults"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    params = yaml.safe_load(text) or {}
    if not params.get("delay_margin", False):
        return lambda speed_mps: 0.0
    delay_s, fraction = params["margin_delay_s"], params["margin_brake_fraction"]
    brake_mps2 = 3.0  # navbench-planner's --brake default, which this test keeps
    return lambda v: v * delay_s + 0.5 * v * v * (1.0 / fraction - 1.0) / brake_mps2


def driver(name, out, *extra):
    return [sys.executable, str(HERE / "task_driver.py"), "--name", name, "--out", str(out), *extra]


def planner(strategy, *extra):
    return [
        str(paths.binary("navbench-planner")),
        "--team",
        "blue",
        "--strategy",
        strategy,
        "--seed",
        "7",
        *extra,
    ]


@pytest.mark.parametrize("strategy", ["vg", "tbb", "tbbes", "tbbes_fb", "ompl"])
def test_strategy_drives_twenty_targets_without_touching_an_area(private_bus, tmp_path, strategy):
    assert strategy in strategies()
    outcome = tmp_path / "outcome.json"
    result = session.run_session(
        tmp_path,
        ["--duration-s", "400", "--realism", "realistic", "--seed", "3"],
        [
            ("driver", driver("driver", outcome, "--targets", "20", "--seed", "11")),
            ("planner-blue", planner(strategy)),
        ],
        timeout_s=900,
    )
    assert result.leftovers == []
    report = json.loads(outcome.read_text())
    outcomes = report["outcomes"]
    assert len(outcomes) == 20, f"only {len(outcomes)} tasks ended"
    unfinished = [o for o in outcomes if not o["finished"]]
    assert not unfinished, f"{strategy}: tasks that timed out: {unfinished}"
    for o in outcomes:
        target = report["targets"][o["task"]]
        assert math.dist(o["final"], target[:2]) < 0.1, o

    log = logs.read_log(result.log_path, ["SIM_TRUTH", "NAV_TELEMETRY"])
    # The robot, as the exact simulator state shows it, never touched a defense area:
    # partially inside means e > -R (reference.md "Defense area").
    touching = [
        defense_area_e(r.x, r.y) > -ROBOT_RADIUS_M
        for m in log.channel("SIM_TRUTH")
        for r in m.robots
    ]
    entries = sum(1 for before, now in zip([False] + touching, touching) if now and not before)
    worst = max(defense_area_e(r.x, r.y) for m in log.channel("SIM_TRUTH") for r in m.robots)
    # Every strategy, plain TBB included (its delay margin, docs/strategies.md "TBB's delay
    # margin"): no entry at all.
    print(f"{strategy}: {entries} defense-area entries, deepest e = {worst:.3f} m")
    assert entries == 0, f"{strategy}: robot entered an area {entries} times, e = {worst:.3f} m"
    telemetry = [t for batch in log.channel("NAV_TELEMETRY") for t in batch.robots]
    assert {t.strategy for t in telemetry} == {strategy}
    finished = {t.task_id for t in telemetry if t.state == 4}
    assert finished == set(range(20))
    # every planning cycle carries a planned trajectory ending near its goal (a single
    # sample once the robot is there and only turns)
    executing = [t for t in telemetry if t.state == 2]
    assert executing and all(t.num_samples >= 1 for t in executing)
    # TBB's delay margin may hold a fast robot's plan back from an area or wall: then the
    # plan ends short of the goal, by at most the margin at the planning speed (it vanishes
    # at rest, so the robot still reaches targets next to an area, asserted above).
    held_back_m = delay_margin_bound(strategy)
    for t in executing:
        miss = math.dist((t.samples[-1].x, t.samples[-1].y), (t.goal_x, t.goal_y))
        assert miss < 0.05 + held_back_m(math.hypot(t.predicted_vx, t.predicted_vy)), (
            strategy,
            t.utime,
            miss,
        )


def test_bad_tasks_are_reported_and_the_robot_holds(private_bus, tmp_path):
    """A target outside the field, an unknown robot and NaN fields: each one line on
    stderr, counted, and the planner keeps running."""
    sender = tmp_path / "bad_tasks.py"
    sender.write_text(BAD_TASK_SENDER)
    outcome = tmp_path / "outcome.json"
    result = session.run_session(
        tmp_path,
        ["--duration-s", "3"],
        [
            ("driver", driver("driver", outcome, "--targets", "1", "--seed", "2")),
            ("bad", [sys.executable, str(sender)]),
            ("planner-blue", planner("tbbes")),
        ],
        timeout_s=120,
    )
    stderr = (tmp_path / "planner-blue.stderr").read_text()
    assert "unknown robot id" in stderr
    assert "outside the field" in stderr
    assert "NaN or infinite" in stderr
    assert result.exit_codes["planner-blue"] == 0
    # the planner's final status carries the counts
    status = [
        s
        for s in logs.read_log(result.log_path, ["PROCESS_STATUS"]).channel("PROCESS_STATUS")
        if s.participant == "planner-blue"
    ]
    counters = dict(zip(status[-1].counter_names, status[-1].counter_values))
    assert (
        counters.get("task_outside_field"),
        counters.get("task_unknown_robot"),
        counters.get("task_not_finite"),
    ) == (1, 1, 1)
    # the NaN task for robot 0 replaced its real one: the robot holds still instead of
    # driving on toward the old target
    last = logs.read_log(result.log_path, ["SIM_TRUTH"]).channel("SIM_TRUTH")[-1]
    robot = next(r for r in last.robots if r.team == 0 and r.id == 0)
    assert math.hypot(robot.vx, robot.vy) < 0.05


BAD_TASK_SENDER = """
import math, time, lcm
from navbench.analysis import messages  # noqa: F401  (puts the types on the path)
from nbmsg import nav_task_t, process_status_t, sim_truth_t, sync_t
lc = lcm.LCM()
sent = {"done": False, "started": False, "gone": False}
def task(task_id, robot, x, y):
    t = nav_task_t(); t.task_id = task_id; t.action = nav_task_t.ACTION_GO; t.team = 0
    t.robot_id = robot; t.target_x = x; t.target_y = y; t.avoid_defense_areas = True
    return t
def on_truth(_c, data):
    truth = sim_truth_t.decode(data); sent["started"] = True
    if truth.frame_number == 60:
        for t in (task(100, 0, 20.0, 0.0), task(101, 42, 0.0, 0.0), task(102, 0, math.nan, 0.0)):
            t.utime = truth.utime
            lc.publish("NAV_TASK", t.encode())
    s = sync_t(); s.utime = truth.utime; s.frame_number = truth.frame_number; s.participant = "bad"
    lc.publish("SYNC", s.encode())
def on_status(_c, data):
    s = process_status_t.decode(data)
    if s.participant == "sim" and s.state >= 2: sent["gone"] = True
lc.subscribe("SIM_TRUTH", on_truth); lc.subscribe("PROCESS_STATUS", on_status)
last = 0
while not sent["gone"]:
    if not sent["started"] and time.monotonic() - last > 0.1:
        s = process_status_t(); s.participant = "bad"; s.state = 0; s.version = "t"
        s.config_hash = ""; s.detail = ""; s.num_counters = 0
        lc.publish("PROCESS_STATUS", s.encode()); last = time.monotonic()
    lc.handle_timeout(50)
"""


def run_traj(lines, *args):
    return subprocess.run(
        [str(paths.binary("navbench-traj")), *args],
        input="\n".join(lines) + "\n",
        capture_output=True,
        text=True,
    )


def test_traj_bangbang_regression_value():
    """(0,0) -> (3,1) at rest with vmax = amax = 3 takes 2.05409 s (reference.md)."""
    query = {
        "start": {"p": [0, 0], "v": [0, 0]},
        "target": {"p": [3, 1], "v": [0, 0]},
        "limits": {"vmax": 3, "amax": 3, "brake": 3},
        "obstacles": [],
        "strategy": "bangbang",
    }
    done = run_traj([json.dumps(query)])
    assert done.returncode == 0, done.stderr
    answer = json.loads(done.stdout)
    assert answer["duration"] == pytest.approx(2.05409, abs=1e-5)
    t, x, y, vx, vy = answer["samples"][-1]
    assert (t, x, y) == pytest.approx((answer["duration"], 3.0, 1.0), abs=1e-9)
    assert (vx, vy) == pytest.approx((0.0, 0.0), abs=1e-9)
    # samples are evenly spaced at the default 0.02 s, and the speed never exceeds vmax
    ts = [s[0] for s in answer["samples"]]
    assert ts[1] - ts[0] == pytest.approx(0.02)
    assert max(math.hypot(s[3], s[4]) for s in answer["samples"]) <= 3.0 + 1e-9


def test_traj_bad_lines_keep_the_stream_aligned():
    good = json.dumps({"start": {"p": [0, 0]}, "target": {"p": [1, 0]}})
    done = run_traj([good, "{not json", json.dumps({"start": {"p": [0, 0]}}), good])
    assert done.returncode == 2
    out = [json.loads(line) for line in done.stdout.splitlines()]
    assert len(out) == 4
    assert "duration" in out[0] and "duration" in out[3]
    assert out[1]["error"].startswith("line 2:")
    assert 'missing object "target"' in out[2]["error"]
    assert done.stderr.count("line 2:") == 1


@pytest.mark.parametrize("strategy", ["vg", "tbb", "tbbes", "tbbes_fb", "ompl"])
def test_traj_strategy_goes_around_a_wall(strategy):
    """A wall of robots across the straight line: every strategy's plan ends at the goal and
    never comes within one robot radius of an obstacle's centre plus its radius."""
    wall = [
        {"type": "circle", "center": [0.0, y], "radius": 0.09} for y in (-0.4, -0.2, 0.0, 0.2, 0.4)
    ]
    query = {
        "start": {"p": [-1.5, 0.0]},
        "target": {"p": [1.5, 0.0]},
        "obstacles": wall,
        "strategy": strategy,
        "seed": 3,
    }
    done = run_traj([json.dumps(query)])
    assert done.returncode == 0, done.stderr
    answer = json.loads(done.stdout)
    samples = answer["samples"]
    assert math.dist(samples[-1][1:3], (1.5, 0.0)) < 0.05
    for _, x, y, _, _ in samples:
        for o in wall:
            assert math.dist((x, y), o["center"]) >= 0.18 - 0.01, (strategy, x, y)
