"""Reading LCM logs: decoding, skipping what is not ours, and truncated tails."""

from __future__ import annotations

import warnings

import lcm
import pytest
from navbench.analysis import logs, messages, wire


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
    frame = logs.truth_robots(log)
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


def telemetry_bytes(plan_status=2, legacy=False):
    """A NAV_TELEMETRY message; `legacy`: in the layout before plan_status (its old
    fingerprint, and no plan_status byte after the strategy name)."""
    msg = messages.nbmsg.nav_telemetry_t()
    msg.utime, msg.task_id, msg.state, msg.strategy = 50000, 7, msg.STATE_PATH_EXECUTION, "tbb"
    msg.plan_status = plan_status
    msg.goal_x = 1.25
    data = msg.encode()
    if not legacy:
        return data
    strategy_end = 8 + 8 + 8 + 1 + 2 + 8 + 1 + 4 + len("tbb") + 1
    return wire.LEGACY_TELEMETRY_FINGERPRINT + data[8:strategy_end] + data[strategy_end + 1 :]


def test_telemetry_carries_the_plan_status_and_old_logs_still_read(tmp_path):
    path = tmp_path / "tel.lcmlog"
    write_log(
        path,
        [
            ("NAV_TELEMETRY", telemetry_bytes(plan_status=3)),
            ("NAV_TELEMETRY", telemetry_bytes(legacy=True)),
        ],
    )
    frames = logs.read_frames(path)
    assert list(frames.telemetry["plan_status"]) == [3, wire.PLAN_STATUS_UNRECORDED]
    assert list(frames.telemetry["goal_x"]) == [1.25, 1.25]
    assert list(frames.telemetry["task_id"]) == [7, 7]
    assert not frames.skipped
