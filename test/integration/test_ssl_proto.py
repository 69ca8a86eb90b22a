"""The league's messages in Python (ssl/proto through protoc --python_out and the protobuf
package from PyPI): every message round-trips, and the field numbers and types of each are
pinned against bytes written by hand (ssl_wire.py, not the protobuf package), so a
renumbering cannot pass. The C++ side has the same pins (ssl/test/proto_test.cpp)."""

from __future__ import annotations

import pytest
from navbench.experiments import ssl_proto
from ssl_wire import body, f32, f64, field, msg, packed, s64, text, u

pb = ssl_proto.load()
det = pb.ssl_vision_detection_pb2
geo = pb.ssl_vision_geometry_pb2
wrap = pb.ssl_vision_wrapper_pb2
rc = pb.ssl_simulation_robot_control_pb2
fb = pb.ssl_simulation_robot_feedback_pb2
sc = pb.ssl_simulation_control_pb2
err = pb.ssl_simulation_error_pb2
common = pb.ssl_gc_common_pb2
ref = pb.ssl_gc_referee_message_pb2
tasks = pb.navbench_tasks_pb2


def every_message():
    """Every message type of every module, nested ones too."""
    found = []

    def walk(descriptor):
        found.append(descriptor)
        for nested in descriptor.nested_types:
            walk(nested)

    for name in ssl_proto.MODULES:
        for descriptor in getattr(pb, name).DESCRIPTOR.message_types_by_name.values():
            walk(descriptor)
    return found


def _sample(field_descriptor, depth):
    F = field_descriptor
    kind = F.type
    if kind == F.TYPE_MESSAGE:
        return None if depth > 8 else "message"
    if kind in (F.TYPE_FLOAT, F.TYPE_DOUBLE):
        return 1.25 + F.number
    if kind == F.TYPE_BOOL:
        return True
    if kind == F.TYPE_STRING:
        return f"field {F.number}"
    if kind == F.TYPE_BYTES:
        return b"\x01\x02"
    if kind == F.TYPE_ENUM:
        return F.enum_type.values[-1].number
    if kind in (F.TYPE_SINT32, F.TYPE_SINT64, F.TYPE_INT32, F.TYPE_INT64):
        return -7 - F.number
    return 7 + F.number


def _repeated(field_descriptor) -> bool:
    # protobuf 7 has is_repeated and no label; 4.21 only label
    if hasattr(field_descriptor, "is_repeated"):
        return bool(field_descriptor.is_repeated)
    return field_descriptor.label == field_descriptor.LABEL_REPEATED


def fill(message, depth=0):
    """Every field of `message` set (one of each oneof: the last), recursively."""
    for F in message.DESCRIPTOR.fields:
        value = _sample(F, depth)
        if value is None:
            continue
        repeated = _repeated(F)
        if value == "message":
            target = getattr(message, F.name).add() if repeated else getattr(message, F.name)
            fill(target, depth + 1)
            if not repeated:
                target.SetInParent()
        elif repeated:
            getattr(message, F.name).extend([value, value])
        else:
            setattr(message, F.name, value)
    return message


@pytest.mark.parametrize("descriptor", every_message(), ids=lambda d: d.full_name)
def test_every_message_round_trips(descriptor):
    from google.protobuf import message_factory

    cls = message_factory.GetMessageClass(descriptor)
    original = fill(cls())
    data = original.SerializeToString()
    back = cls()
    back.ParseFromString(data)
    assert back == original
    assert back.SerializeToString() == data


def test_every_module_is_loaded():
    assert len(every_message()) >= 30


# --- the field numbers and types, pinned ---------------------------------------------------


def pinned(message, expected: bytes):
    assert message.SerializeToString() == expected
    back = type(message)()
    back.ParseFromString(expected)
    assert back == message


def robot_bytes():
    return body(
        field(1, f32(0.75)),
        field(2, u(3)),
        field(3, f32(-1200.5)),
        field(4, f32(850.0)),
        field(5, f32(1.5)),
        field(6, f32(320.0)),
        field(7, f32(240.0)),
        field(8, f32(150.0)),
    )


def test_vision_detection_is_pinned():
    robot = det.SSL_DetectionRobot(
        confidence=0.75,
        robot_id=3,
        x=-1200.5,
        y=850.0,
        orientation=1.5,
        pixel_x=320.0,
        pixel_y=240.0,
        height=150.0,
    )
    pinned(robot, robot_bytes())
    ball = det.SSL_DetectionBall(
        confidence=1.0, area=12, x=10.0, y=-20.0, z=0.5, pixel_x=1.0, pixel_y=2.0
    )
    ball_bytes = body(
        field(1, f32(1.0)),
        field(2, u(12)),
        field(3, f32(10.0)),
        field(4, f32(-20.0)),
        field(5, f32(0.5)),
        field(6, f32(1.0)),
        field(7, f32(2.0)),
    )
    pinned(ball, ball_bytes)
    frame = det.SSL_DetectionFrame(
        frame_number=42, t_capture=12.5, t_sent=12.5625, camera_id=1, t_capture_camera=12.25
    )
    frame.balls.append(ball)
    frame.robots_yellow.append(robot)
    frame.robots_blue.append(robot)
    frame_bytes = body(
        field(1, u(42)),
        field(2, f64(12.5)),
        field(3, f64(12.5625)),
        field(4, u(1)),
        field(5, msg(ball_bytes)),
        field(6, msg(robot_bytes())),
        field(7, msg(robot_bytes())),
        field(8, f64(12.25)),
    )
    pinned(frame, frame_bytes)
    packet = wrap.SSL_WrapperPacket(detection=frame, source=wrap.SSL_SOURCE_OTHER)
    pinned(packet, body(field(1, msg(frame_bytes)), field(3, u(1))))


def test_vision_geometry_is_pinned():
    size = geo.SSL_GeometryFieldSize(
        field_length=9000,
        field_width=6000,
        goal_width=1000,
        goal_depth=180,
        boundary_width=300,
        penalty_area_depth=1000,
        penalty_area_width=2000,
        center_circle_radius=500,
        line_thickness=10,
        goal_center_to_penalty_mark=6000,
        goal_height=155,
        ball_radius=21.5,
        max_robot_radius=90.0,
        boundary_width_goal_line=301,
        goal_substitution_area_width=302,
    )
    line = size.field_lines.add(name="L", thickness=10.0, type=geo.TopTouchLine)
    line.p1.x, line.p1.y, line.p2.x, line.p2.y = -1.0, 2.0, 3.0, -4.0
    arc = size.field_arcs.add(name="C", radius=500.0, a1=0.0, a2=6.0, thickness=10.0)
    arc.center.x, arc.center.y = 0.0, 0.0
    arc.type = geo.CenterCircle
    line_bytes = body(
        field(1, text("L")),
        field(2, msg(field(1, f32(-1.0)), field(2, f32(2.0)))),
        field(3, msg(field(1, f32(3.0)), field(2, f32(-4.0)))),
        field(4, f32(10.0)),
        field(5, u(2)),
    )
    arc_bytes = body(
        field(1, text("C")),
        field(2, msg(field(1, f32(0.0)), field(2, f32(0.0)))),
        field(3, f32(500.0)),
        field(4, f32(0.0)),
        field(5, f32(6.0)),
        field(6, f32(10.0)),
        field(7, u(1)),
    )
    size_bytes = body(
        field(1, u(9000)),
        field(2, u(6000)),
        field(3, u(1000)),
        field(4, u(180)),
        field(5, u(300)),
        field(6, msg(line_bytes)),
        field(7, msg(arc_bytes)),
        field(8, u(1000)),
        field(9, u(2000)),
        field(10, u(500)),
        field(11, u(10)),
        field(12, u(6000)),
        field(13, u(155)),
        field(14, f32(21.5)),
        field(15, f32(90.0)),
        field(16, u(301)),
        field(17, u(302)),
    )
    pinned(size, size_bytes)
    data = geo.SSL_GeometryData(field=size)
    data.models.SetInParent()
    calib = data.calib.add(
        camera_id=2, focal_length=1.0, principal_point_x=2.0, principal_point_y=3.0
    )
    calib.distortion, calib.q0, calib.q1, calib.q2, calib.q3 = 4.0, 5.0, 6.0, 7.0, 8.0
    calib.tx, calib.ty, calib.tz = 9.0, 10.0, 11.0
    calib_bytes = body(
        field(1, u(2)),
        *(field(n, f32(float(n - 1))) for n in range(2, 13)),
    )
    geometry_bytes = body(field(1, msg(size_bytes)), field(2, msg(calib_bytes)), field(3, msg()))
    pinned(data, geometry_bytes)
    pinned(wrap.SSL_WrapperPacket(geometry=data), field(2, msg(geometry_bytes)))


def test_robot_control_is_pinned():
    control = rc.RobotControl()
    local = control.robot_commands.add(id=1, kick_speed=3.0, kick_angle=0.0, dribbler_speed=900.0)
    local.move_command.local_velocity.forward = 1.0
    local.move_command.local_velocity.left = -0.5
    local.move_command.local_velocity.angular = 2.0
    world = control.robot_commands.add(id=2)
    world.move_command.global_velocity.x = 0.25
    world.move_command.global_velocity.y = 0.5
    world.move_command.global_velocity.angular = -1.0
    wheels = control.robot_commands.add(id=15)
    wv = wheels.move_command.wheel_velocity
    wv.front_right, wv.back_right, wv.back_left, wv.front_left = 0.1, 0.2, 0.3, 0.4
    expected = body(
        field(
            1,
            msg(
                field(1, u(1)),
                field(
                    2,
                    msg(field(2, msg(field(1, f32(1.0)), field(2, f32(-0.5)), field(3, f32(2.0))))),
                ),
                field(3, f32(3.0)),
                field(4, f32(0.0)),
                field(5, f32(900.0)),
            ),
        ),
        field(
            1,
            msg(
                field(1, u(2)),
                field(
                    2,
                    msg(
                        field(3, msg(field(1, f32(0.25)), field(2, f32(0.5)), field(3, f32(-1.0))))
                    ),
                ),
            ),
        ),
        field(
            1,
            msg(
                field(1, u(15)),
                field(
                    2,
                    msg(
                        field(
                            1,
                            msg(*(field(n, f32(0.1 * n)) for n in range(1, 5))),
                        )
                    ),
                ),
            ),
        ),
    )
    pinned(control, expected)
    answer = fb.RobotControlResponse()
    answer.errors.add(code="UNKNOWN_ROBOT", message="id 9")
    answer.feedback.add(id=1, dribbler_ball_contact=True)
    pinned(
        answer,
        body(
            field(1, msg(field(1, text("UNKNOWN_ROBOT")), field(2, text("id 9")))),
            field(2, msg(field(1, u(1)), field(2, u(1)))),
        ),
    )


def test_simulator_control_is_pinned():
    command = sc.SimulatorCommand()
    ball = command.control.teleport_ball
    ball.x, ball.y, ball.z, ball.vx, ball.vy, ball.vz = 1.0, 2.0, 3.0, 4.0, 5.0, 6.0
    ball.teleport_safely, ball.roll, ball.by_force = True, True, True
    robot = command.control.teleport_robot.add()
    robot.id.id, robot.id.team = 4, common.BLUE
    robot.x, robot.y, robot.orientation = -1.5, 0.5, 3.0
    robot.v_x, robot.v_y, robot.v_angular = 0.25, -0.25, 1.0
    robot.present, robot.by_force = True, False
    command.control.simulation_speed = 1.0
    command.config.vision_port = 10020
    ball_bytes = body(
        *(field(n, f32(float(n))) for n in range(1, 7)),
        field(7, u(1)),
        field(8, u(1)),
        field(9, u(1)),
    )
    robot_bytes_ = body(
        field(1, msg(field(1, u(4)), field(2, u(2)))),
        field(2, f32(-1.5)),
        field(3, f32(0.5)),
        field(4, f32(3.0)),
        field(5, f32(0.25)),
        field(6, f32(-0.25)),
        field(7, f32(1.0)),
        field(8, u(1)),
        field(9, u(0)),
    )
    expected = body(
        field(1, msg(field(1, msg(ball_bytes)), field(2, msg(robot_bytes_)), field(3, f32(1.0)))),
        field(2, msg(field(4, u(10020)))),
    )
    pinned(command, expected)
    answer = sc.SimulatorResponse()
    answer.errors.add(code="BY_FORCE_UNSUPPORTED", message="teleported")
    pinned(
        answer,
        field(1, msg(field(1, text("BY_FORCE_UNSUPPORTED")), field(2, text("teleported")))),
    )
    assert (common.UNKNOWN, common.YELLOW, common.BLUE) == (0, 1, 2)


def team_info_bytes(name: str) -> bytes:
    return body(
        field(1, text(name)),
        field(2, u(1)),
        field(3, u(0)),
        field(4, packed(120000000, 5)),
        field(5, u(2)),
        field(6, u(4)),
        field(7, u(300000000)),
        field(8, u(0)),
    )


def test_referee_is_pinned():
    referee = ref.Referee(
        packet_timestamp=1700000000000000,
        stage=ref.Referee.NORMAL_FIRST_HALF,
        stage_time_left=-5,
        command=ref.Referee.BALL_PLACEMENT_BLUE,
        command_counter=7,
        command_timestamp=1699999999000000,
        blue_team_on_positive_half=False,
        next_command=ref.Referee.FORCE_START,
    )
    for team, name in ((referee.yellow, "Y"), (referee.blue, "B")):
        team.name, team.score, team.red_cards = name, 1, 0
        team.yellow_card_times.extend([120000000, 5])
        team.yellow_cards, team.timeouts, team.timeout_time, team.goalkeeper = 2, 4, 300000000, 0
    referee.designated_position.x, referee.designated_position.y = 100.0, -200.0
    expected = body(
        field(1, u(1700000000000000)),
        field(2, u(1)),
        field(3, s64(-5)),
        field(4, u(17)),
        field(5, u(7)),
        field(6, u(1699999999000000)),
        field(7, msg(team_info_bytes("Y"))),
        field(8, msg(team_info_bytes("B"))),
        field(9, msg(field(1, f32(100.0)), field(2, f32(-200.0)))),
        field(10, u(0)),
        field(12, u(3)),
    )
    pinned(referee, expected)
    commands = ref.Referee.Command
    assert [commands.Value(n) for n in ("HALT", "STOP", "NORMAL_START", "FORCE_START")] == [
        0,
        1,
        2,
        3,
    ]


def test_navbench_task_list_is_pinned():
    task_list = tasks.NavbenchTaskList(t_sent=12.5, scenario_done=False)
    task = task_list.tasks.add(
        task_id=3,
        target_x=1.5,
        target_y=-0.5,
        target_orientation=0.25,
        avoid_defense_areas=True,
        max_speed=2.0,
        t_issued=11.0,
        target_index=1,
    )
    task.robot.id, task.robot.team = 0, common.BLUE
    expected = body(
        field(1, f64(12.5)),
        field(
            2,
            msg(
                field(1, u(3)),
                field(2, msg(field(1, u(0)), field(2, u(2)))),
                field(3, f32(1.5)),
                field(4, f32(-0.5)),
                field(5, f32(0.25)),
                field(6, u(1)),
                field(7, f32(2.0)),
                field(8, f64(11.0)),
                field(9, u(1)),
            ),
        ),
        field(3, u(0)),
    )
    pinned(task_list, expected)
