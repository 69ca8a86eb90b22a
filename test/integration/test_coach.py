"""navbench-coach end to end on a private bus: the simulator, a planner and the coach play
the three-task scenario (scenarios/e2e/three_tasks.yaml) to the end.

* With the real planner (navbench-planner): every task finishes in the log. Skipped, with
  the reason, while that binary is not built.
* With a stand-in planner (this file run as a program: a proportional controller that
  reports Finish), so the coach's own bus behaviour is tested whatever the planner's
  state: setup through SIM_CONTROL, NAV_TASK, TASK_EVENT, SIM_CONTROL stop at the end.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest
from navbench import paths
from navbench.analysis import logs
from navbench.experiments import session

SCENARIO = paths.repo_root() / "scenarios" / "e2e" / "three_tasks.yaml"
EVENT_START, EVENT_FINISH, EVENT_DONE = 0, 2, 6
# guard: the coach stops the simulator itself; this only ends a run that hangs
GUARD_DURATION_S = "90"


def coach_argv(out_dir: Path, name: str = "coach"):
    return [
        str(paths.binary("navbench-coach")),
        "--scenario",
        str(SCENARIO),
        "--name",
        name,
        "--summary-json",
        str(out_dir / "coach_summary.json"),
    ]


def sim_args():
    printed = subprocess.run(
        [str(paths.binary("navbench-coach")), "--scenario", str(SCENARIO), "--print-sim-args"],
        capture_output=True,
        text=True,
        check=True,
    )
    return printed.stdout.split() + ["--duration-s", GUARD_DURATION_S]


def check_every_task_finished(result, out_dir: Path):
    log = logs.read_log(result.log_path, ["TASK_EVENT", "NAV_TASK", "SIM_CONTROL", "SIM_TRUTH"])
    events = log.channel("TASK_EVENT")
    measured = [e for e in events if e.measured]
    started = [e.task_id for e in measured if e.event == EVENT_START]
    finished = [e.task_id for e in measured if e.event == EVENT_FINISH]
    assert started == [1, 2, 3]
    assert finished == [1, 2, 3], [(e.task_id, e.event, e.detail) for e in measured]
    assert events[-1].event == EVENT_DONE
    assert events[-1].detail == "3 tasks: 3 finished, 0 timed out, 0 cut by HALT"
    assert all(e.scenario == "e2e_three_tasks" for e in events)
    # each Finish happened with the robot (sim truth) near that task's target
    for e in measured:
        if e.event == EVENT_FINISH:
            assert math.hypot(e.robot_x - e.target_x, e.robot_y - e.target_y) < 0.15, e.task_id
    # setup first (reset + placement), the stop request last
    controls = log.channel("SIM_CONTROL")
    assert controls[0].reset and controls[0].num_placements == 1
    assert controls[-1].stop
    # the run ended at the coach's request, well before the guard
    assert result.sim_summary["sim_time_s"] < float(GUARD_DURATION_S) - 1
    summary = json.loads((out_dir / "coach_summary.json").read_text())
    assert summary == {
        "scenario": "e2e_three_tasks",
        "done": True,
        "total": 3,
        "finished": 3,
        "timed_out": 0,
        "halt_cut": 0,
        "cancelled": 0,
    }


def test_three_task_demo_with_the_real_planner(private_bus, tmp_path):
    planner = paths.build_dir() / "bin" / "navbench-planner"
    if not planner.exists():
        pytest.skip(f"{planner} is not built yet (the planner node is a separate issue)")
    result = session.run_session(
        tmp_path,
        sim_args(),
        [
            ("coach", coach_argv(tmp_path)),
            (
                "planner-blue",
                [
                    str(planner),
                    "--team",
                    "blue",
                    "--strategy",
                    os.environ.get("NAVBENCH_E2E_STRATEGY", "tbbes"),
                ],
            ),
        ],
        timeout_s=300,
    )
    check_every_task_finished(result, tmp_path)


def test_three_task_demo_with_a_stand_in_planner(private_bus, tmp_path):
    result = session.run_session(
        tmp_path,
        sim_args(),
        [
            ("coach", coach_argv(tmp_path)),
            ("stand-in", [sys.executable, __file__, "stand-in-planner", "stand-in", "blue"]),
        ],
        timeout_s=300,
    )
    check_every_task_finished(result, tmp_path)


def test_check_reports_a_broken_file_with_its_line(tmp_path):
    broken = tmp_path / "broken.yaml"
    broken.write_text(SCENARIO.read_text().replace("others: static", "others: static\nspeed: 2"))
    result = subprocess.run(
        [str(paths.binary("navbench-coach")), "--check", str(SCENARIO), str(broken)],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 1
    assert f"{SCENARIO}: ok: e2e_three_tasks, 3 tasks" in result.stdout
    line = SCENARIO.read_text().splitlines().index("others: static") + 2
    assert (
        result.stderr.strip() == f"{broken}:{line}: speed: unknown key (known here: "
        "format, name, description, seed, field, realism, robot_limits, task_timeout_s, "
        "avoid_defense_areas, ball, robots, others, measured, swaps, marking, referee)"
    )


def stand_in_planner(name: str, team: str) -> int:
    """A lockstep participant that drives one team's robots to their NAV_TASK targets from
    SIM_TRUTH with a proportional law and reports Finish on NAV_TELEMETRY."""
    import time

    import lcm
    from navbench.analysis import messages

    nb = messages.nbmsg
    wire_team = nb.team_t.BLUE if team == "blue" else nb.team_t.YELLOW
    lc = lcm.LCM()
    tasks = {}  # robot id -> [task_id, x, y]
    state = {"started": False, "stop": False}

    def on_task(_channel, data):
        msg = nb.nav_task_t.decode(data)
        if msg.team != wire_team:
            return
        if msg.action == nb.nav_task_t.ACTION_CANCEL:
            tasks.pop(msg.robot_id, None)
        else:
            tasks[msg.robot_id] = [msg.task_id, msg.target_x, msg.target_y]

    def on_status(_channel, data):
        msg = nb.process_status_t.decode(data)
        if msg.participant == "sim" and msg.state in (
            nb.process_status_t.STATE_STOPPING,
            nb.process_status_t.STATE_FAILED,
        ):
            state["stop"] = True

    def on_truth(_channel, data):
        truth = nb.sim_truth_t.decode(data)
        state["started"] = True
        out = nb.team_commands_t()
        out.utime = truth.utime
        out.team = wire_team
        batch = nb.nav_telemetry_batch_t()
        batch.utime, batch.vision_frame, batch.team = truth.utime, truth.frame_number, wire_team
        for robot in truth.robots:
            if robot.team != wire_team or robot.id not in tasks:
                continue
            task_id, tx, ty = tasks[robot.id]
            dx, dy = tx - robot.x, ty - robot.y
            dist = math.hypot(dx, dy)
            speed = min(1.5, 2.5 * dist)
            command = nb.robot_command_t()
            command.id = robot.id
            command.frame = nb.robot_command_t.FRAME_FIELD
            if dist > 1e-6:
                command.vx, command.vy = speed * dx / dist, speed * dy / dist
            out.commands.append(command)
            telemetry = nb.nav_telemetry_t()
            telemetry.utime = truth.utime
            telemetry.team = wire_team
            telemetry.robot_id = robot.id
            telemetry.task_id = task_id
            telemetry.strategy = "stand-in"
            telemetry.goal_x, telemetry.goal_y = tx, ty
            telemetry.distance_to_goal = dist
            slow = math.hypot(robot.vx, robot.vy) < 0.1
            telemetry.state = (
                nb.nav_telemetry_t.STATE_FINISH
                if dist < 0.03 and slow
                else nb.nav_telemetry_t.STATE_PATH_EXECUTION
            )
            batch.robots.append(telemetry)
        out.num_commands = len(out.commands)
        # one NAV_TELEMETRY batch per cycle, as a planner sends it
        batch.num_robots = len(batch.robots)
        if batch.robots:
            lc.publish("NAV_TELEMETRY", batch.encode())
        lc.publish(f"COMMANDS_{team.upper()}", out.encode())
        sync = nb.sync_t()
        sync.utime = truth.utime
        sync.frame_number = truth.frame_number
        sync.participant = name
        lc.publish("SYNC", sync.encode())

    for channel, handler in (
        ("NAV_TASK", on_task),
        ("PROCESS_STATUS", on_status),
        ("SIM_TRUTH", on_truth),
    ):
        lc.subscribe(channel, handler).set_queue_capacity(0)
    last_ready = 0.0
    deadline = time.monotonic() + 120
    while not state["stop"] and time.monotonic() < deadline:
        if not state["started"] and time.monotonic() - last_ready > 0.1:
            ready = nb.process_status_t()
            ready.participant = name
            ready.state = nb.process_status_t.STATE_READY
            ready.pid = os.getpid()
            lc.publish("PROCESS_STATUS", ready.encode())
            last_ready = time.monotonic()
        lc.handle_timeout(50)
    # A participant that announced itself announces its end (docs/lockstep.md): that is
    # how the recorder's account knows it has everything this process sent.
    bye = nb.process_status_t()
    bye.participant = name
    bye.state = nb.process_status_t.STATE_STOPPING
    bye.pid = os.getpid()
    lc.publish("PROCESS_STATUS", bye.encode())
    return 0


if __name__ == "__main__" and len(sys.argv) == 4 and sys.argv[1] == "stand-in-planner":
    sys.exit(stand_in_planner(sys.argv[2], sys.argv[3]))
