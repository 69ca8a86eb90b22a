"""Logs without SIM_TRUTH (vision_truth.py): robot tracks and speeds from VISION, hand-computed."""

from __future__ import annotations

import warnings

import pytest
from navbench.analysis import logs, messages, synthetic, vision_truth

nb = messages.nbmsg


def vision(frame: int, capture_utime: int, robots):
    msg = nb.vision_frame_t()
    msg.utime = capture_utime + 50_000
    msg.capture_utime = capture_utime
    msg.frame_number = frame
    msg.sim_frame = frame
    for team, robot_id, x, y in robots:
        r = nb.robot_detection_t()
        r.team, r.id, r.x, r.y, r.theta, r.confidence = team, robot_id, x, y, 0.0, 1.0
        msg.robots.append(r)
    msg.num_robots = len(msg.robots)
    msg.num_balls = 0
    return msg


def straight_line_log(path, frames=61, speed_mps=1.2):
    """Blue 0 along x at `speed_mps` for 1 s at 60 Hz; yellow 3 standing at (1, -1)."""
    with synthetic.LogWriter(path) as log:
        for k in range(frames):
            t_us = 1_000_000 + round(k * 1e6 / 60)
            robots = [(nb.team_t.BLUE, 0, speed_mps * (k / 60), 0.5), (nb.team_t.YELLOW, 3, 1, -1)]
            log.write(t_us + 50_000, "VISION", vision(k, t_us, robots))
    return path


def test_a_log_without_truth_is_measured_from_vision_and_says_so(tmp_path):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        frames = logs.read_frames(straight_line_log(tmp_path / "v.lcmlog"))
    assert frames.truth_source == "VISION"
    assert any("no SIM_TRUTH in the log" in str(w.message) for w in caught)
    blue = frames.truth[(frames.truth["team"] == nb.team_t.BLUE) & (frames.truth["id"] == 0)]
    assert len(blue) == 61
    assert blue["utime"].iloc[0] == 1_000_000  # capture time, not publish time
    # central differences over 0.1 s of a straight line at 1.2 m/s: 1.2, but for the
    # times rounded to the microsecond (6e-6 m/s at most)
    assert blue["vx"].to_numpy() == pytest.approx([1.2] * 61, abs=1e-5)
    assert blue["vy"].to_numpy() == pytest.approx([0.0] * 61, abs=1e-12)


def test_robot_summary_of_a_straight_line(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        frames = logs.read_frames(straight_line_log(tmp_path / "v.lcmlog"))
    summary = vision_truth.robot_summary(frames.truth).set_index(["team", "id"])
    blue = summary.loc[("blue", 0)]
    # 60 intervals of 1/60 s (rounded to us): 1 s seen, 1.2 m at 1.2 m/s
    assert blue["seen_s"] == pytest.approx(1.0, abs=1e-6)
    assert blue["frames"] == 61
    assert blue["distance_m"] == pytest.approx(1.2, abs=1e-3)
    assert blue["mean_speed_mps"] == pytest.approx(1.2, abs=1e-3)
    assert blue["max_speed_mps"] == pytest.approx(1.2, abs=1e-3)
    standing = summary.loc[("yellow", 3)]
    assert standing["distance_m"] == 0 and standing["max_speed_mps"] == 0


def test_a_log_with_truth_keeps_it_and_counts_vision_unused(tmp_path):
    path = tmp_path / "t.lcmlog"
    with synthetic.LogWriter(path) as log:
        log.write(1000, "VISION", vision(0, 1000, [(nb.team_t.BLUE, 0, 0.0, 0.0)]))
        log.write(1000, "SIM_TRUTH", synthetic.truth_msg(1000, [(0, 0, 0.0, 0.0, 0.0, 0.0)]))
    frames = logs.read_frames(path)
    assert frames.truth_source == "SIM_TRUTH"
    assert frames.skipped["unused:VISION"] == 1


def test_speeds_of_a_single_sighting_are_zero():
    table = vision_truth.truth_from_vision([(5, 0, nb.team_t.BLUE, 1, 0.3, 0.4, 0.0)])
    assert table[["vx", "vy"]].to_numpy().tolist() == [[0.0, 0.0]]
