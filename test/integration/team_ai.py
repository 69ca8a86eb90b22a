"""A small "team AI" of the tests' own that speaks only the league's protocols: protobuf over
UDP, no LCM. It listens to SSL vision (224.5.23.2:10020) and to navbench's task list
(NavbenchTaskList, 224.5.23.2:10050), and drives each robot that has a task to its target
with a proportional law, sent as RobotControl global velocities to 10301 (blue) / 10302
(yellow). It leaves when the task list says the scenario is done, or after --seconds.

    python team_ai.py [--seconds S] [--hostile]     (prints a JSON summary on stdout)

--hostile also sends one packet of each hostile kind to every gateway port first (random
bytes, another message type, a truncated message, an unknown robot, NaN and 1e9
velocities, a teleport outside the field) and counts the answers.
"""

from __future__ import annotations

import argparse
import json
import math
import random
import select
import socket
import struct
import sys
import time

from navbench.experiments import ssl_proto

VISION = ("224.5.23.2", 10020)
TASKS = ("224.5.23.2", 10050)
GATEWAY = "127.0.0.1"
SIM_PORT, BLUE_PORT, YELLOW_PORT = 10300, 10301, 10302
GAIN_PER_S = 2.0
SPEED_MAX_MPS = 1.5
DEADBAND_M = 0.01

pb = ssl_proto.load()


def multicast_listener(group: str, port: int) -> socket.socket:
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    sock.bind((group, port))
    request = struct.pack("4s4s", socket.inet_aton(group), socket.inet_aton("0.0.0.0"))
    sock.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, request)
    sock.setblocking(False)
    return sock


def hostile_packets():
    """(port, kind, bytes) of every hostile kind, on every port that takes input."""
    rng = random.Random(15)
    noise = bytes(rng.randrange(256) for _ in range(64))
    wrong = pb.ssl_vision_wrapper_pb2.SSL_WrapperPacket()
    wrong.detection.frame_number, wrong.detection.t_capture = 1, 1.0
    wrong.detection.t_sent, wrong.detection.camera_id = 1.0, 0
    control = pb.ssl_simulation_robot_control_pb2.RobotControl()
    command = control.robot_commands.add(id=0)
    command.move_command.global_velocity.x = 1.0
    command.move_command.global_velocity.y = 0.0
    command.move_command.global_velocity.angular = 0.0
    truncated = control.SerializeToString()[:-3]

    def velocity(robot_id, speed):
        out = pb.ssl_simulation_robot_control_pb2.RobotControl()
        move = out.robot_commands.add(id=robot_id).move_command.global_velocity
        move.x, move.y, move.angular = speed, 0.0, 0.0
        return out.SerializeToString()

    far = pb.ssl_simulation_control_pb2.SimulatorCommand()
    robot = far.control.teleport_robot.add()
    robot.id.id, robot.id.team = 0, pb.ssl_gc_common_pb2.BLUE
    robot.x, robot.y, robot.orientation = 50.0, 0.0, 0.0
    packets = []
    for port in (BLUE_PORT, YELLOW_PORT, SIM_PORT):
        packets += [
            (port, "random_bytes", noise),
            (port, "wrong_type", wrong.SerializeToString()),
            (port, "truncated", truncated),
        ]
    packets += [
        (BLUE_PORT, "unknown_robot", velocity(14, 0.5)),
        (BLUE_PORT, "nan_velocity", velocity(0, float("nan"))),
        (BLUE_PORT, "huge_velocity", velocity(0, 1e9)),
        (SIM_PORT, "outside_field", far.SerializeToString()),
    ]
    return packets


def send_hostile(sender: socket.socket) -> int:
    sent = 0
    for port, _kind, data in hostile_packets():
        sender.sendto(data, (GATEWAY, port))
        sent += 1
        time.sleep(0.01)
    return sent


class TeamAi:
    def __init__(self):
        self.robots = {}  # (team, id) -> (x_m, y_m)
        self.tasks = {}  # (team, id) -> (x_m, y_m)
        self.done = False
        self.vision_packets = 0
        self.task_lists = 0
        self.commands = 0
        self.answers = 0
        self.answer_errors = {}

    def on_vision(self, data: bytes) -> None:
        packet = pb.ssl_vision_wrapper_pb2.SSL_WrapperPacket()
        packet.ParseFromString(data)
        if not packet.HasField("detection"):
            return
        self.vision_packets += 1
        for team, robots in (
            ("blue", packet.detection.robots_blue),
            ("yellow", packet.detection.robots_yellow),
        ):
            for robot in robots:
                self.robots[(team, robot.robot_id)] = (robot.x / 1000.0, robot.y / 1000.0)

    def on_tasks(self, data: bytes) -> None:
        task_list = pb.navbench_tasks_pb2.NavbenchTaskList()
        task_list.ParseFromString(data)
        self.task_lists += 1
        blue = pb.ssl_gc_common_pb2.BLUE
        self.tasks = {
            ("blue" if t.robot.team == blue else "yellow", t.robot.id): (t.target_x, t.target_y)
            for t in task_list.tasks
        }
        self.done = self.done or task_list.scenario_done

    def control(self, team: str) -> bytes:
        out = pb.ssl_simulation_robot_control_pb2.RobotControl()
        for (robot_team, robot_id), (tx, ty) in self.tasks.items():
            if robot_team != team or (team, robot_id) not in self.robots:
                continue
            x, y = self.robots[(team, robot_id)]
            dx, dy = tx - x, ty - y
            distance = math.hypot(dx, dy)
            speed = 0.0 if distance < DEADBAND_M else min(SPEED_MAX_MPS, GAIN_PER_S * distance)
            move = out.robot_commands.add(id=robot_id).move_command.global_velocity
            move.x = speed * dx / distance if distance > 0 else 0.0
            move.y = speed * dy / distance if distance > 0 else 0.0
            move.angular = 0.0
        return out.SerializeToString() if out.robot_commands else b""

    def on_answer(self, data: bytes) -> None:
        answer = pb.ssl_simulation_robot_feedback_pb2.RobotControlResponse()
        try:
            answer.ParseFromString(data)
        except Exception:  # noqa: BLE001 - the summary counts it
            self.answer_errors["undecodable"] = self.answer_errors.get("undecodable", 0) + 1
            return
        self.answers += 1
        for error in answer.errors:
            self.answer_errors[error.code] = self.answer_errors.get(error.code, 0) + 1


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--seconds", type=float, default=120.0)
    parser.add_argument("--hostile", action="store_true")
    args = parser.parse_args()
    vision = multicast_listener(*VISION)
    tasks = multicast_listener(*TASKS)
    control = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    control.setblocking(False)
    ai = TeamAi()
    hostile_sent = 0
    end = time.monotonic() + args.seconds
    while time.monotonic() < end and not ai.done:
        ready, _, _ = select.select([vision, tasks, control], [], [], 0.05)
        for sock in ready:
            data = sock.recv(65536)
            if sock is vision:
                ai.on_vision(data)
                for team, port in (("blue", BLUE_PORT), ("yellow", YELLOW_PORT)):
                    packet = ai.control(team)
                    if packet:
                        control.sendto(packet, (GATEWAY, port))
                        ai.commands += 1
            elif sock is tasks:
                ai.on_tasks(data)
                if args.hostile and not hostile_sent and ai.tasks:
                    hostile_sent = send_hostile(control)
            else:
                ai.on_answer(data)
    print(
        json.dumps(
            {
                "done": ai.done,
                "vision_packets": ai.vision_packets,
                "task_lists": ai.task_lists,
                "commands": ai.commands,
                "answers": ai.answers,
                "answer_errors": ai.answer_errors,
                "hostile_sent": hostile_sent,
            }
        )
    )
    return 0 if ai.done else 1


if __name__ == "__main__":
    sys.exit(main())
