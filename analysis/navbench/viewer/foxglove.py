"""A run as MCAP with Foxglove's published protobuf schemas (``navbench export --mcap``).

Foxglove cannot read LCM; this is the way in. Log time is sim time (ns from the run's
t = 0). Topics:

- ``/field``: the field's lines (one foxglove.SceneUpdate at the start);
- ``/robots``: every SIM_TRUTH frame: a cylinder, a heading arrow and the id per robot,
  the ball as a sphere (entities ``robot/TEAM:ID``, ``ball``);
- ``/plan``: every NAV_TELEMETRY cycle: its planned trajectory as a line strip, its goal
  and the obstacles it planned around (entity ``plan/TEAM:ID``, replaced each cycle);
- ``/task_state``: navbench.TaskState (an enum of nav_telemetry_t's states, with the task
  and robot) at every change of a robot's state;
- ``/referee/events``: foxglove.Log per foul, and ``/referee/markers`` a marker on the
  field that lasts EVENT_SHOWN_S; ``/referee/state``: foxglove.Log per game state change;
- ``/tasks``: foxglove.Log per coach task event (Start, Change Target, Finish, ...).

The layout (foxglove_layout.json beside this file) opens these in a 3D panel, a state
transitions panel and two log panels.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Dict, Iterator, List, Tuple

import numpy as np
from foxglove_schemas_protobuf.ArrowPrimitive_pb2 import ArrowPrimitive
from foxglove_schemas_protobuf.Color_pb2 import Color
from foxglove_schemas_protobuf.CylinderPrimitive_pb2 import CylinderPrimitive
from foxglove_schemas_protobuf.LinePrimitive_pb2 import LinePrimitive
from foxglove_schemas_protobuf.Log_pb2 import Log
from foxglove_schemas_protobuf.Point3_pb2 import Point3
from foxglove_schemas_protobuf.Pose_pb2 import Pose
from foxglove_schemas_protobuf.Quaternion_pb2 import Quaternion
from foxglove_schemas_protobuf.SceneEntity_pb2 import SceneEntity
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate
from foxglove_schemas_protobuf.SpherePrimitive_pb2 import SpherePrimitive
from foxglove_schemas_protobuf.TextPrimitive_pb2 import TextPrimitive
from foxglove_schemas_protobuf.Vector3_pb2 import Vector3
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from mcap_protobuf.writer import Writer

from navbench.viewer import events as run_events
from navbench.viewer.index import RunIndex

LAYOUT = Path(__file__).resolve().parent / "foxglove_layout.json"
FRAME_ID = "field"
EVENT_SHOWN_S = 3.0
ROBOT_HEIGHT_M = 0.15
TEAM_RGBA = {0: (0.12, 0.53, 0.9, 1.0), 1: (0.99, 0.85, 0.21, 1.0)}
PLAN_RGBA = (1.0, 0.57, 0.0, 1.0)
OBSTACLE_RGBA = (1.0, 0.32, 0.32, 0.8)
LINE_RGBA = (1.0, 1.0, 1.0, 0.9)


def _task_state_class():
    """navbench.TaskState: a protobuf message with nav_telemetry_t's states as an enum
    (Foxglove publishes no enum schema; this one is described in the file itself)."""
    proto = descriptor_pb2.FileDescriptorProto(name="navbench/TaskState.proto", package="navbench")
    proto.syntax = "proto3"
    enum = proto.enum_type.add(name="State")
    names = sorted(run_events.NAV_STATE_NAMES.items())
    if 0 not in dict(names):
        enum.value.add(name="STATE_UNSET", number=0)
    for number, name in names:
        enum.value.add(name=name, number=number)
    message = proto.message_type.add(name="TaskState")
    fields = [("task_id", 3), ("team", 5), ("robot_id", 5), ("state", 14), ("state_name", 9)]
    for number, (name, kind) in enumerate(fields, start=1):
        field = message.field.add(name=name, number=number, type=kind, label=1)
        if name == "state":
            field.type_name = ".navbench.State"
    pool = descriptor_pool.DescriptorPool()
    pool.Add(proto)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName("navbench.TaskState"))


TaskState = _task_state_class()


def _colour(rgba) -> Color:
    r, g, b, a = rgba
    return Color(r=r, g=g, b=b, a=a)


def _pose(x: float, y: float, z: float = 0.0, theta: float = 0.0) -> Pose:
    half = theta / 2.0
    return Pose(
        position=Vector3(x=x, y=y, z=z),
        orientation=Quaternion(x=0.0, y=0.0, z=math.sin(half), w=math.cos(half)),
    )


def _ns(utime: int, first_utime: int) -> int:
    return max(0, int(utime) - int(first_utime)) * 1000


def _entity(entity_id: str, stamp_ns: int) -> SceneEntity:
    entity = SceneEntity(id=entity_id, frame_id=FRAME_ID)
    entity.timestamp.FromNanoseconds(stamp_ns)
    return entity


def _line(points: List[Tuple[float, float]], rgba, thickness_px: float, loop=False):
    kind = LinePrimitive.LINE_LOOP if loop else LinePrimitive.LINE_STRIP
    return LinePrimitive(
        type=kind,
        pose=_pose(0.0, 0.0),
        thickness=thickness_px,
        scale_invariant=True,
        points=[Point3(x=float(x), y=float(y), z=0.0) for x, y in points],
        color=_colour(rgba),
    )


def _rectangle(x0: float, y0: float, x1: float, y1: float) -> List[Tuple[float, float]]:
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


def field_update(field: Dict[str, float]) -> SceneUpdate:
    """The field's lines: outline, halfway and centre lines, centre circle, defense areas
    and goals (blue defends negative x)."""
    hl, hw = field["length"] / 2, field["width"] / 2
    entity = _entity("field", 0)
    entity.lines.append(_line(_rectangle(-hl, -hw, hl, hw), LINE_RGBA, 2, loop=True))
    entity.lines.append(_line([(0, -hw), (0, hw)], LINE_RGBA, 2))
    entity.lines.append(_line([(-hl, 0), (hl, 0)], LINE_RGBA, 2))
    circle = [
        (field["circle"] * math.cos(a), field["circle"] * math.sin(a))
        for a in np.linspace(0, 2 * math.pi, 48, endpoint=False)
    ]
    entity.lines.append(_line(circle, LINE_RGBA, 2, loop=True))
    dw, dd, gw, gd = (
        field[k] for k in ("defense_width", "defense_depth", "goal_width", "goal_depth")
    )
    for sign, team in ((-1, 0), (1, 1)):
        line = sign * hl
        area = _rectangle(min(line, line - sign * dd), -dw / 2, max(line, line - sign * dd), dw / 2)
        entity.lines.append(_line(area, LINE_RGBA, 2, loop=True))
        goal = [
            (line, -gw / 2),
            (line + sign * gd, -gw / 2),
            (line + sign * gd, gw / 2),
            (line, gw / 2),
        ]
        entity.lines.append(_line(goal, TEAM_RGBA[team], 4))
    return SceneUpdate(entities=[entity])


def robots_update(index: RunIndex, frame: int, stamp_ns: int) -> SceneUpdate:
    """One SIM_TRUTH frame: each robot and the ball."""
    rows = index.robot_rows(frame)
    radius = index.meta["robot_radius_m"]
    update = SceneUpdate()
    for team, rid, pose in zip(
        index["robot_team"][rows], index["robot_id"][rows], index["robot_pose"][rows]
    ):
        x, y, theta = (float(v) for v in pose[:3])
        entity = _entity(f"robot/{int(team)}:{int(rid)}", stamp_ns)
        colour = _colour(TEAM_RGBA.get(int(team), (0.6, 0.6, 0.6, 1.0)))
        size = Vector3(x=2 * radius, y=2 * radius, z=ROBOT_HEIGHT_M)
        entity.cylinders.append(
            CylinderPrimitive(
                pose=_pose(x, y, ROBOT_HEIGHT_M / 2, theta),
                size=size,
                bottom_scale=1.0,
                top_scale=1.0,
                color=colour,
            )
        )
        entity.arrows.append(
            ArrowPrimitive(
                pose=_pose(x, y, ROBOT_HEIGHT_M + 0.01, theta),
                shaft_length=radius,
                shaft_diameter=0.02,
                head_length=0.04,
                head_diameter=0.05,
                color=_colour((0.1, 0.1, 0.1, 1.0)),
            )
        )
        entity.texts.append(
            TextPrimitive(
                pose=_pose(x, y, ROBOT_HEIGHT_M + 0.05),
                billboard=True,
                font_size=14,
                scale_invariant=True,
                color=_colour(LINE_RGBA),
                text=str(int(rid)),
            )
        )
        update.entities.append(entity)
    ball = index["ball_xy"][frame]
    if np.isfinite(ball).all():
        entity = _entity("ball", stamp_ns)
        entity.spheres.append(
            SpherePrimitive(
                pose=_pose(float(ball[0]), float(ball[1]), 0.0215),
                size=Vector3(x=0.043, y=0.043, z=0.043),
                color=_colour((1.0, 0.43, 0.0, 1.0)),
            )
        )
        update.entities.append(entity)
    return update


def plan_update(index: RunIndex, row: int, stamp_ns: int) -> SceneUpdate:
    """One telemetry cycle: the plan, the goal and the obstacles planned around."""
    from navbench.viewer import scene

    tel = scene.telemetry_dict(index, row)
    entity = _entity(f"plan/{tel['team']}:{tel['robot_id']}", stamp_ns)
    plan = [(s[1], s[2]) for s in tel["plan"] if s[1] is not None]
    if len(plan) > 1:
        entity.lines.append(_line(plan, PLAN_RGBA, 3))
    if tel["goal"][0] is not None:
        gx, gy = tel["goal"]
        cross = [
            (gx - 0.06, gy - 0.06),
            (gx + 0.06, gy + 0.06),
            (gx - 0.06, gy + 0.06),
            (gx + 0.06, gy - 0.06),
        ]
        entity.lines.append(
            LinePrimitive(
                type=LinePrimitive.LINE_LIST,
                pose=_pose(0, 0),
                thickness=3,
                scale_invariant=True,
                color=_colour((1.0, 0.25, 0.5, 1.0)),
                points=[Point3(x=x, y=y, z=0) for x, y in cross],
            )
        )
    for o in tel["obstacles"]:
        if o["kind"] == 3:
            r = o["radius"] or 0.0
            box = _rectangle(o["x"] - r, o["y"] - r, o["max_x"] + r, o["max_y"] + r)
            entity.lines.append(_line(box, OBSTACLE_RGBA, 2, loop=True))
        else:
            ring = [
                (o["x"] + o["radius"] * math.cos(a), o["y"] + o["radius"] * math.sin(a))
                for a in np.linspace(0, 2 * math.pi, 24, endpoint=False)
            ]
            entity.lines.append(_line(ring, OBSTACLE_RGBA, 2, loop=True))
    entity.metadata.add(key="state", value=tel["state"])
    entity.metadata.add(key="task_id", value=str(tel["task_id"]))
    return SceneUpdate(entities=[entity])


def _log(stamp_ns: int, level: int, name: str, message: str) -> Log:
    log = Log(level=level, name=name, message=message)
    log.timestamp.FromNanoseconds(stamp_ns)
    return log


def _task_states(index: RunIndex) -> Iterator[Tuple[int, object]]:
    """(utime, TaskState) at every change of a robot's (task, state)."""
    columns = index.meta["telemetry_columns"]
    values = index["tel_values"]
    order = index["tel_by_robot"]
    last: Dict[Tuple[int, int], Tuple[int, int]] = {}
    out = []
    for row in order:
        v = values[row]
        team, rid = int(v[columns.index("team")]), int(v[columns.index("robot_id")])
        task, state = int(v[columns.index("task_id")]), int(v[columns.index("state")])
        if last.get((team, rid)) == (task, state):
            continue
        last[(team, rid)] = (task, state)
        name = run_events.NAV_STATE_NAMES.get(state, str(state))
        message = TaskState(task_id=task, team=team, robot_id=rid, state=state, state_name=name)
        out.append((int(v[columns.index("utime")]), message))
    return iter(sorted(out, key=lambda item: item[0]))


def messages(index: RunIndex) -> Iterator[Tuple[str, int, object]]:
    """Every (topic, log time ns, message) of the run, topic by topic."""
    first = index.meta["first_utime"]
    yield "/field", 0, field_update(index.meta["field"])
    for frame, utime in enumerate(index["frame_utime"]):
        stamp = _ns(utime, first)
        yield "/robots", stamp, robots_update(index, frame, stamp)
    utimes = index["tel_values"][:, index.meta["telemetry_columns"].index("utime")]
    for row in np.argsort(utimes, kind="stable"):
        stamp = _ns(utimes[row], first)
        yield "/plan", stamp, plan_update(index, int(row), stamp)
    for utime, state in _task_states(index):
        yield "/task_state", _ns(utime, first), state
    yield from _referee(index, first)
    for e in index.meta["task_events"]:
        stamp = _ns(e["utime"], first)
        robot = f"{e['team']}:{e['robot_id']}"
        text = f"task {e['task_id']} {e['event']} robot {robot} target {e['target']}"
        yield "/tasks", stamp, _log(stamp, Log.INFO, "coach", text)


def _referee(index: RunIndex, first: int) -> Iterator[Tuple[str, int, object]]:
    for e in index.meta["game_events"]:
        stamp = _ns(e["utime"], first)
        text = f"{e['type']} by {e['by_team']} violator {e['violator']} victim {e['victim']}"
        yield "/referee/events", stamp, _log(stamp, Log.WARNING, "referee", text)
        if e["x"] is None:
            continue
        marker = _entity(f"event/{e['utime']}/{e['type']}", stamp)
        marker.lifetime.FromNanoseconds(int(EVENT_SHOWN_S * 1e9))
        ring = [
            (e["x"] + 0.15 * math.cos(a), e["y"] + 0.15 * math.sin(a))
            for a in np.linspace(0, 2 * math.pi, 24, endpoint=False)
        ]
        marker.lines.append(_line(ring, (1.0, 0.09, 0.27, 1.0), 4, loop=True))
        marker.texts.append(
            TextPrimitive(
                pose=_pose(e["x"], e["y"] + 0.25, 0.1),
                billboard=True,
                font_size=14,
                scale_invariant=True,
                color=_colour((1.0, 0.09, 0.27, 1.0)),
                text=e["type"],
            )
        )
        yield "/referee/markers", stamp, SceneUpdate(entities=[marker])
    for change in index.meta["referee"]:
        stamp = _ns(change["utime"], first)
        yield "/referee/state", stamp, _log(stamp, Log.INFO, "referee", change["state"])


def export(index: RunIndex, out: Path) -> Dict:
    """Writes the run to `out` (MCAP, zstd chunks, messages in log-time order within each
    topic); returns the count of messages and the topics."""
    out.parent.mkdir(parents=True, exist_ok=True)
    counts: Dict[str, int] = {}
    with open(out, "wb") as stream:
        writer = Writer(stream, profile="")
        for topic, stamp, message in messages(index):
            writer.write_message(
                topic, message, log_time=stamp, publish_time=stamp, sequence=counts.get(topic, 0)
            )
            counts[topic] = counts.get(topic, 0) + 1
        writer.finish()
    return {"messages": sum(counts.values()), "topics": counts}
