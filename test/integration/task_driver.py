"""A minimal lockstep participant for the planner's end-to-end test: it places one robot,
gives it seeded random targets one after another (the next when the planner reports
Finish, or after a timeout), then stops the simulator. The real coach (navbench-coach) plays
scenarios; this driver exists so that the planner's own test needs nothing but the
simulator and the planner.

Usage: python task_driver.py --name NAME --team blue --robot 0 --targets N --seed S
       --out targets.json
"""

from __future__ import annotations

import argparse
import json
import math
import random
import sys
import time

import lcm
from navbench.analysis import messages  # noqa: F401  (puts the generated types on the path)
from nbmsg import (
    nav_task_t,
    nav_telemetry_batch_t,
    process_status_t,
    robot_placement_t,
    sim_control_t,
    sim_truth_t,
    sync_t,
    team_t,
)

FIELD_HALF_LENGTH_M = 4.5
FIELD_HALF_WIDTH_M = 3.0
DEFENSE_DEPTH_M = 1.0
DEFENSE_HALF_WIDTH_M = 1.0
# Targets keep this far from the defense areas and the field lines, so that reaching one never
# requires touching an area.
TARGET_MARGIN_M = 0.3


def outside_defense_areas(x: float, y: float, margin: float) -> bool:
    in_x = abs(x) > FIELD_HALF_LENGTH_M - DEFENSE_DEPTH_M - margin
    in_y = abs(y) < DEFENSE_HALF_WIDTH_M + margin
    return not (in_x and in_y)


def random_targets(count: int, seed: int):
    rng = random.Random(seed)
    out = []
    while len(out) < count:
        x = rng.uniform(
            -FIELD_HALF_LENGTH_M + TARGET_MARGIN_M, FIELD_HALF_LENGTH_M - TARGET_MARGIN_M
        )
        y = rng.uniform(-FIELD_HALF_WIDTH_M + TARGET_MARGIN_M, FIELD_HALF_WIDTH_M - TARGET_MARGIN_M)
        if not outside_defense_areas(x, y, TARGET_MARGIN_M):
            continue
        # at least a metre per task, so each one is a real drive
        if out and math.hypot(x - out[-1][0], y - out[-1][1]) < 1.0:
            continue
        out.append((x, y, rng.uniform(-math.pi, math.pi)))
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--name", default="driver")
    parser.add_argument("--team", choices=["blue", "yellow"], default="blue")
    parser.add_argument("--robot", type=int, default=0)
    parser.add_argument("--targets", type=int, default=20)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--timeout-s", type=float, default=12.0, help="per task, sim time")
    parser.add_argument("--out", required=True, help="JSON file: targets and outcomes")
    args = parser.parse_args(argv)

    team = team_t.BLUE if args.team == "blue" else team_t.YELLOW
    targets = random_targets(args.targets, args.seed)
    lc = lcm.LCM()
    state = {
        "started": False,
        "gone": False,
        "finished": set(),
        "task": -1,
        "issued_at": 0,
        "outcomes": [],
        "stop_sent": False,
        "frame": 0,
    }

    def on_telemetry(_channel, data):
        for t in nav_telemetry_batch_t.decode(data).robots:
            if t.team == team and t.robot_id == args.robot and t.state == t.STATE_FINISH:
                state["finished"].add(t.task_id)

    def on_status(_channel, data):
        s = process_status_t.decode(data)
        if s.participant == "sim" and s.state in (
            process_status_t.STATE_STOPPING,
            process_status_t.STATE_FAILED,
        ):
            state["gone"] = True

    def publish_task(utime: int, index: int):
        x, y, theta = targets[index]
        task = nav_task_t()
        task.utime = utime
        task.task_id = index
        task.action = nav_task_t.ACTION_GO
        task.team = team
        task.robot_id = args.robot
        task.target_x, task.target_y, task.target_theta = x, y, theta
        task.avoid_defense_areas = True
        task.max_speed = 0.0
        lc.publish("NAV_TASK", task.encode())
        state["task"] = index
        state["issued_at"] = utime

    def on_truth(_channel, data):
        truth = sim_truth_t.decode(data)
        state["started"] = True
        if truth.frame_number == 0:
            control = sim_control_t()
            control.utime = truth.utime
            control.seq = 1
            placement = robot_placement_t()
            placement.team, placement.id, placement.present = team, args.robot, True
            placement.x, placement.y, placement.theta = -2.0, 0.0, 0.0
            control.placements = [placement]
            control.num_placements = 1
            lc.publish("SIM_CONTROL", control.encode())
        elif truth.frame_number == 30 and state["task"] < 0:
            publish_task(truth.utime, 0)
        elif state["task"] >= 0 and not state["stop_sent"]:
            index = state["task"]
            done = index in state["finished"]
            timed_out = truth.utime - state["issued_at"] > args.timeout_s * 1e6
            if done or timed_out:
                robot = next(
                    (r for r in truth.robots if r.team == team and r.id == args.robot), None
                )
                state["outcomes"].append(
                    {
                        "task": index,
                        "finished": done,
                        "time_s": (truth.utime - state["issued_at"]) / 1e6,
                        "final": [robot.x, robot.y] if robot else None,
                    }
                )
                if index + 1 < len(targets):
                    publish_task(truth.utime, index + 1)
                else:
                    control = sim_control_t()
                    control.utime = truth.utime
                    control.stop = True
                    control.num_placements = 0
                    lc.publish("SIM_CONTROL", control.encode())
                    state["stop_sent"] = True
        sync = sync_t()
        sync.utime = truth.utime
        sync.frame_number = truth.frame_number
        sync.participant = args.name
        lc.publish("SYNC", sync.encode())

    for channel, handler in (
        ("NAV_TELEMETRY", on_telemetry),
        ("PROCESS_STATUS", on_status),
        ("SIM_TRUTH", on_truth),
    ):
        lc.subscribe(channel, handler).set_queue_capacity(0)

    last_ready = 0.0
    deadline = time.monotonic() + 600.0
    while not state["gone"] and time.monotonic() < deadline:
        if not state["started"] and time.monotonic() - last_ready > 0.1:
            status = process_status_t()
            status.participant = args.name
            status.state = process_status_t.STATE_READY
            status.version, status.config_hash, status.detail = "test", "", "waiting"
            status.num_counters = 0
            lc.publish("PROCESS_STATUS", status.encode())
            last_ready = time.monotonic()
        lc.handle_timeout(50)
    with open(args.out, "w") as f:
        json.dump({"targets": targets, "outcomes": state["outcomes"]}, f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
