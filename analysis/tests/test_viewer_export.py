"""navbench export --mcap (issue 16 §6): the MCAP read back with the mcap reader and
compared with the log."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory
from navbench.analysis import logs
from navbench.viewer import foxglove
from navbench.viewer import index as run_index
from viewer_runs import CRASH_UTIME, CRASH_XY, crash_run


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    folder = tmp_path_factory.mktemp("export") / "run"
    log = crash_run(folder, tasks=2)
    out = folder / "run.mcap"
    from navbench.cli import main

    assert main.main(["export", str(folder), "--mcap", str(out)]) == 0
    with open(out, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        decoded = [
            (channel.topic, message.log_time, proto, schema.name)
            for schema, channel, message, proto in reader.iter_decoded_messages()
        ]
    return logs.read_frames(log), decoded, run_index.open_index(folder)


def by_topic(decoded, topic):
    return [(t, p, s) for top, t, p, s in decoded if top == topic]


def test_every_truth_frame_is_a_scene_update_of_its_robots(exported):
    frames, decoded, index = exported
    robots = by_topic(decoded, "/robots")
    truth = frames.truth
    times = np.unique(truth["utime"].to_numpy())
    assert len(robots) == len(times)
    assert {s for _, _, s in robots} == {"foxglove.SceneUpdate"}
    first = int(times[0])
    for k in (0, len(times) // 2, len(times) - 1):
        log_time, update, _ = robots[k]
        assert log_time == (int(times[k]) - first) * 1000
        rows = truth[truth["utime"] == times[k]]
        poses = {
            e.id: e.cylinders[0].pose.position for e in update.entities if e.id.startswith("robot/")
        }
        assert len(poses) == len(rows)
        for r in rows.itertuples():
            p = poses[f"robot/{r.team}:{r.id}"]
            assert (p.x, p.y) == pytest.approx((r.x, r.y), abs=1e-9)


def test_every_cycle_plan_is_a_line_strip_of_its_samples(exported):
    frames, decoded, _ = exported
    plans = by_topic(decoded, "/plan")
    assert len(plans) == len(frames.telemetry)
    order = np.argsort(frames.telemetry["utime"].to_numpy(), kind="stable")
    for k in (0, len(plans) // 2):
        row = frames.telemetry.iloc[order[k]]
        start, count = int(row["sample_start"]), int(row["num_samples"])
        line = plans[k][1].entities[0].lines[0]
        got = [(p.x, p.y) for p in line.points]
        want = frames.samples[start : start + count, 1:3]
        np.testing.assert_allclose(np.array(got), want, atol=1e-6)  # the page's 6 digits
        # then the goal's cross, then one outline per obstacle planned around (issue 17)
        obstacles = getattr(frames, "obstacles", None)
        n = 0 if obstacles is None else int((obstacles["telemetry_row"] == order[k]).sum())
        assert len(plans[k][1].entities[0].lines) == 2 + n


def test_task_states_are_an_enum_over_time(exported):
    frames, decoded, _ = exported
    states = by_topic(decoded, "/task_state")
    assert {s for _, _, s in states} == {"navbench.TaskState"}
    enum = states[0][1].DESCRIPTOR.fields_by_name["state"].enum_type
    assert enum is not None and "PATH_EXECUTION" in enum.values_by_name
    tel = frames.telemetry.sort_values("utime", kind="stable")
    changes = (tel[["task_id", "state"]].diff().abs().sum(axis=1) > 0).sum() + 1
    assert len(states) == changes  # one robot: one message per change of (task, state)
    assert [p.state_name for _, p, _ in states[:2]] == [
        enum.values_by_number[p.state].name for _, p, _ in states[:2]
    ]


def test_referee_events_and_the_layout(exported):
    _, decoded, index = exported
    events = by_topic(decoded, "/referee/events")
    crash = [p for _, p, _ in events if p.message.startswith("BOT_CRASH_UNIQUE")]
    assert len(crash) == 1
    markers = by_topic(decoded, "/referee/markers")
    first = index.meta["first_utime"]
    t, update, _ = next(m for m in markers if "BOT_CRASH_UNIQUE" in m[1].entities[0].id)
    assert t == (CRASH_UTIME - first) * 1000
    ring = update.entities[0].lines[0].points
    centre = (np.mean([p.x for p in ring]), np.mean([p.y for p in ring]))
    assert centre == pytest.approx(CRASH_XY, abs=1e-9)
    tasks = by_topic(decoded, "/tasks")
    assert len(tasks) == len(index.meta["task_events"])
    layout = json.loads(Path(foxglove.LAYOUT).read_text())
    topics = layout["configById"]["3D!navbench-field"]["topics"]
    assert {"/field", "/robots", "/plan", "/referee/markers"} <= set(topics)
