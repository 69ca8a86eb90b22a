"""Reading LCM logs: decoding, skipping what is not ours, and truncated tails."""

from __future__ import annotations

import warnings
from pathlib import Path

import lcm
import pytest
from navbench.analysis import log_tables, logs, messages, synthetic, wire


def write_log(path, events):
    log = lcm.EventLog(str(path), "w", overwrite=True)
    for utime, (channel, data) in enumerate(events):
        log.write_event(utime, channel, data)
    log.close()


def truth(frame):
    msg = messages.nbmsg.sim_truth_t()
    msg.utime = frame * 16667
    msg.frame_number = frame
    robot = messages.nbmsg.robot_state_t()
    robot.team, robot.id, robot.x, robot.vx = 0, 3, 0.1 * frame, 1.5
    msg.robots = [robot]
    msg.num_robots = 1
    return msg.encode()


def test_decodes_by_fingerprint_and_skips_self_test_and_garbage(tmp_path):
    path = tmp_path / "a.lcmlog"
    write_log(
        path,
        [
            ("LCM_SELF_TEST", b"lcm self test"),
            ("SIM_TRUTH", truth(0)),
            ("SIM_TRUTH", truth(1)),
            ("JUNK", b"\x01\x02\x03\x04\x05\x06\x07\x08x"),
        ],
    )
    log = logs.read_log(path)
    assert [m.frame_number for m in log.channel("SIM_TRUTH")] == [0, 1]
    assert log.skipped == {"ignored:LCM_SELF_TEST": 1, "undecodable:JUNK": 1}
    frame = log_tables.truth_robots(log)
    assert list(frame["x"]) == pytest.approx([0.0, 0.1])
    assert list(frame["t_s"]) == pytest.approx([0.0, 0.016667])


def test_truncated_log_gives_the_events_before_the_cut_and_a_warning(tmp_path):
    path = tmp_path / "t.lcmlog"
    write_log(path, [("SIM_TRUTH", truth(k)) for k in range(10)])
    data = path.read_bytes()
    path.write_bytes(data[: len(data) - 40])  # cut inside the last event
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        log = logs.read_log(path)
    assert [m.frame_number for m in log.channel("SIM_TRUTH")] == list(range(9))
    assert log.problems and any(
        "truncated" in str(w.message) or "corrupt" in str(w.message) for w in caught
    )


def test_missing_and_empty_logs_are_clear_errors(tmp_path):
    with pytest.raises(logs.LogError, match="no such log"):
        logs.read_log(tmp_path / "missing.lcmlog")
    (tmp_path / "empty.lcmlog").write_bytes(b"")
    with pytest.raises(logs.LogError, match="empty"):
        logs.read_log(tmp_path / "empty.lcmlog")


DATA = Path(__file__).parent / "data"


def robot(task_id=7, plan_status=2, samples=(), obstacles=(), robot_id=0, utime=50000):
    msg = synthetic.telemetry_msg(
        utime,
        task_id,
        2,
        "tbb",
        samples,
        robot_id=robot_id,
        goal=(1.25, 0.0),
        plan_status=plan_status,
        obstacles=obstacles,
    )
    return msg


def old_layout_bytes(plan_status=2, legacy=False):
    """One nav_telemetry_t per message as logs before issue 17 hold it: the layout with
    plan_status (no obstacle count at the end, its own fingerprint), or with `legacy` the
    one before plan_status (no plan_status byte after the strategy name either)."""
    data = robot(plan_status=plan_status).encode()[:-2]  # drop num_obstacles (0)
    if not legacy:
        return wire.PLAN_STATUS_TELEMETRY_FINGERPRINT + data[8:]
    strategy_end = 8 + 8 + 8 + 1 + 2 + 8 + 1 + 4 + len("tbb") + 1
    return wire.LEGACY_TELEMETRY_FINGERPRINT + data[8:strategy_end] + data[strategy_end + 1 :]


CIRCLE = (1, 0.5, -0.25, 0.5, -0.25, 1.0, 0.0, 0.18)
BOX = (3, -5.2, -1.0, -4.0, 1.0, 0.0, 0.0, 0.09)


def test_a_batch_gives_one_row_per_robot_with_its_samples_and_obstacles(tmp_path):
    path = tmp_path / "batch.lcmlog"
    robots = [
        robot(3, samples=[(0.0, 1.0, 2.0, 0.0, 0.0)], obstacles=[CIRCLE, BOX], robot_id=0),
        robot(
            4,
            samples=[(0.0, -1.0, 0.0, 0.0, 0.0), (0.5, -0.5, 0.0, 1.0, 0.0)],
            robot_id=2,
            obstacles=[BOX],
        ),
    ]
    write_log(path, [("NAV_TELEMETRY", synthetic.batch_msg(robots).encode())])
    frames = logs.read_frames(path)
    assert list(frames.telemetry["task_id"]) == [3, 4]
    assert list(frames.telemetry["robot_id"]) == [0, 2]
    assert list(frames.telemetry["num_samples"]) == [1, 2]
    assert list(frames.telemetry["sample_start"]) == [0, 1]
    assert frames.samples[:, 1].tolist() == [1.0, -1.0, -0.5]
    obstacles = frames.obstacles
    assert list(obstacles.columns) == ["telemetry_row", *wire.OBSTACLE_COLUMNS]
    assert obstacles["telemetry_row"].tolist() == [0, 0, 1]
    assert obstacles["kind"].tolist() == [1, 3, 3]
    assert obstacles.iloc[0][wire.OBSTACLE_COLUMNS[1:]].tolist() == list(CIRCLE[1:])
    assert obstacles.iloc[2][wire.OBSTACLE_COLUMNS[1:]].tolist() == list(BOX[1:])
    assert not frames.skipped
    # the tables do without the obstacles and get the same rows
    lean = logs.read_frames(path, obstacles=False)
    assert lean.obstacles is None
    assert lean.telemetry.equals(frames.telemetry)


def test_logs_of_both_older_layouts_still_read_with_no_obstacles(tmp_path):
    path = tmp_path / "tel.lcmlog"
    write_log(
        path,
        [
            ("NAV_TELEMETRY", old_layout_bytes(plan_status=3)),
            ("NAV_TELEMETRY", old_layout_bytes(legacy=True)),
            ("NAV_TELEMETRY", synthetic.batch_msg([robot(plan_status=1)]).encode()),
        ],
    )
    frames = logs.read_frames(path)
    assert list(frames.telemetry["plan_status"]) == [3, wire.PLAN_STATUS_UNRECORDED, 1]
    assert list(frames.telemetry["goal_x"]) == [1.25, 1.25, 1.25]
    assert list(frames.telemetry["task_id"]) == [7, 7, 7]
    assert len(frames.obstacles) == 0
    assert not frames.skipped


@pytest.mark.parametrize(
    "name, fingerprint",
    [
        ("plan_status_layout.lcmlog", wire.PLAN_STATUS_TELEMETRY_FINGERPRINT),
        ("legacy_layout.lcmlog", wire.LEGACY_TELEMETRY_FINGERPRINT),
    ],
)
def test_logs_planners_wrote_before_the_batch_still_read(name, fingerprint):
    """Twelve NAV_TELEMETRY events (and the task events around them) of runs recorded by
    the planners of before: one message per robot, with plan_status and no obstacles
    (main at 1566852), and before plan_status (9e46748)."""
    events = list(logs.iter_events(DATA / name))
    telemetry = [data for channel, _, data in events if channel == "NAV_TELEMETRY"]
    assert len(telemetry) == 12
    assert {data[:8] for data in telemetry} == {fingerprint}
    frames = logs.read_frames(DATA / name)
    assert len(frames.telemetry) == 12 and not frames.skipped
    assert set(frames.telemetry["strategy"]) == {"tbbes"}
    assert frames.telemetry["num_samples"].sum() == len(frames.samples) > 0
    assert frames.telemetry["utime"].is_monotonic_increasing
    assert set(frames.telemetry["state"]) <= {1, 2}
    legacy = fingerprint == wire.LEGACY_TELEMETRY_FINGERPRINT
    assert (frames.telemetry["plan_status"] == wire.PLAN_STATUS_UNRECORDED).all() == legacy
    assert len(frames.obstacles) == 0


@pytest.mark.parametrize("cut", ["short", "padded", "negative_count"])
def test_a_malformed_batch_is_skipped_whole(tmp_path, cut):
    data = synthetic.batch_msg([robot(obstacles=[CIRCLE]), robot(robot_id=1)]).encode()
    bad = {
        "short": data[:-3],
        "padded": data + b"\0",
        "negative_count": data[: 8 + 17] + b"\xff\xff" + data[8 + 19 :],
    }[cut]
    path = tmp_path / "bad.lcmlog"
    write_log(path, [("NAV_TELEMETRY", bad), ("NAV_TELEMETRY", data)])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        frames = logs.read_frames(path)
    assert frames.skipped == {"malformed:NAV_TELEMETRY": 1}
    assert list(frames.telemetry["robot_id"]) == [0, 1]
    assert frames.obstacles["telemetry_row"].tolist() == [0]


def test_implausible_obstacles_go_alone_and_follow_their_rows(tmp_path):
    nan_circle = (1, float("nan"), 0.0, 0.0, 0.0, 0.0, 0.0, 0.18)
    robots = [
        robot(1, obstacles=[BOX], robot_id=1),
        robot(2, obstacles=[BOX, CIRCLE], robot_id=99),  # no such robot: the row goes
        robot(3, obstacles=[nan_circle, CIRCLE, (9, *CIRCLE[1:])], robot_id=3),
    ]
    path = tmp_path / "implausible.lcmlog"
    write_log(path, [("NAV_TELEMETRY", synthetic.batch_msg(robots).encode())])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        frames = logs.read_frames(path)
    assert list(frames.telemetry["task_id"]) == [1, 3]
    assert frames.obstacles["telemetry_row"].tolist() == [0, 1]
    assert frames.obstacles["kind"].tolist() == [3, 1]
    assert frames.skipped["implausible:NAV_TELEMETRY"] == 1
    assert frames.skipped["implausible:NAV_TELEMETRY obstacle"] == 2


@pytest.mark.parametrize("field", ["utime", "team"])
def test_a_batch_whose_robots_disagree_with_it_is_dropped_whole(tmp_path, field):
    """A planner's batch holds robots of its own time and team only; a batch that does not
    (a forged or corrupt one) is implausible as a whole, like the coach's check."""
    good = [robot(1, robot_id=1), robot(2, robot_id=2)]
    bad = synthetic.batch_msg([robot(3, robot_id=3), robot(4, robot_id=4)])
    setattr(bad, field, 60000 if field == "utime" else 1)
    path = tmp_path / "inconsistent.lcmlog"
    events = [synthetic.batch_msg(good).encode(), bad.encode()]
    write_log(path, [("NAV_TELEMETRY", data) for data in events])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        frames = logs.read_frames(path)
    assert list(frames.telemetry["task_id"]) == [1, 2]
    assert frames.skipped["implausible:NAV_TELEMETRY"] == 2
