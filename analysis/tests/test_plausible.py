"""Hostile but decodable messages in a log never reach the tables (navbench.analysis.plausible).

Each case is one message a run's processes could not have sent, next to valid ones; the
valid rows must come through untouched and the bad one be counted once as implausible.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from navbench.analysis import logs, plausible

PATH = [(0.0, 0.0, 0.0, 1.0, 0.0), (0.5, 0.5, 0.0, 1.0, 0.0)]


def _read(script, tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return logs.read_frames(script.write(tmp_path / "a.lcmlog"))


def _valid_telemetry(script):
    script.telemetry(100_000, 1, 2, PATH, goal=(1.0, 0.0), position=(0.0, 0.0))
    script.telemetry(116_667, 1, 2, PATH, goal=(1.0, 0.0), position=(0.02, 0.0))
    return script


@pytest.mark.parametrize(
    "case, spoil",
    [
        ("unknown team", dict(team=7)),
        ("robot id above 15", dict(robot_id=999)),
        ("negative time", dict(utime=-1_000_000)),
        ("state outside the enum", dict(state=99)),
        ("NaN goal", dict(goal=(math.nan, 0.0))),
        ("infinite vision position", dict(position=(math.inf, 0.0))),
        ("goal a million metres away", dict(goal=(1.0e6, 0.0))),
        (
            "NaN in a planned sample",
            dict(samples=[(0.0, 0.0, 0.0, 0.0, 0.0), (0.1, math.nan, 0.0, 0.0, 0.0)]),
        ),
        ("planned sample 11 m from the centre", dict(samples=[(0.0, 11.0, 0.0, 0.0, 0.0)])),
        ("planned sample at 25 m/s", dict(samples=[(0.0, 0.0, 0.0, 25.0, 0.0)])),
        ("planned sample at negative time", dict(samples=[(-0.1, 0.0, 0.0, 0.0, 0.0)])),
    ],
)
def test_implausible_telemetry_is_dropped_with_its_samples(script, tmp_path, case, spoil):
    _valid_telemetry(script)
    kw = dict(
        utime=108_000,
        task_id=1,
        state=2,
        samples=[(0.0, 3.0, 3.0, 0.0, 0.0)] * 3,
        goal=(1.0, 0.0),
        position=(0.0, 0.0),
    )
    kw.update(spoil)
    script.telemetry(kw.pop("utime"), kw.pop("task_id"), kw.pop("state"), kw.pop("samples"), **kw)
    frames = _read(script, tmp_path)
    assert frames.skipped["implausible:NAV_TELEMETRY"] == 1, case
    assert frames.telemetry["utime"].tolist() == [100_000, 116_667], case
    # the valid rows keep exactly their own samples, re-indexed
    assert frames.telemetry["sample_start"].tolist() == [0, 2]
    assert frames.telemetry["num_samples"].tolist() == [2, 2]
    np.testing.assert_array_equal(frames.samples, np.array(PATH + PATH))


def test_valid_telemetry_is_kept_whole(script, tmp_path):
    # 9.9 m from the centre on a planned path is still a plan (paths may leave the field
    # around a defense area); the last row has no samples at all
    _valid_telemetry(script)
    script.telemetry(133_333, 1, 4, [(0.0, 9.9, 0.0, 19.0, 0.0)], team=1, robot_id=15)
    script.telemetry(150_000, -1, 0, [])
    frames = _read(script, tmp_path)
    assert "implausible:NAV_TELEMETRY" not in frames.skipped
    assert len(frames.telemetry) == 4
    assert frames.telemetry["sample_start"].tolist() == [0, 2, 4, 5]
    assert len(frames.samples) == 5


@pytest.mark.parametrize(
    "case, robots, utime",
    [
        ("unknown team", [(7, 0, 0.0, 0.0, 0.0, 0.0)], 50_000),
        ("id above 15", [(0, 16, 0.0, 0.0, 0.0, 0.0)], 50_000),
        ("NaN position", [(0, 0, math.nan, 0.0, 0.0, 0.0)], 50_000),
        ("10.5 m from the centre", [(0, 0, 0.0, 10.5, 0.0, 0.0)], 50_000),
        ("infinite speed", [(0, 0, 0.0, 0.0, -math.inf, 0.0)], 50_000),
        ("negative time", [(0, 0, 0.0, 0.0, 0.0, 0.0)], -1_000_000),
    ],
)
def test_an_implausible_truth_frame_is_dropped_whole(script, tmp_path, case, robots, utime):
    script.truth(0, [(0, 0, 0.0, 0.0, 0.0, 0.0), (1, 3, 1.0, 1.0, 0.0, 0.0)])
    # the bad robot rides with a good one: the whole frame goes
    script.truth(utime, [(0, 1, 2.0, 2.0, 0.0, 0.0), *robots])
    script.truth(100_000, [(0, 0, 0.1, 0.0, 1.0, 0.0), (1, 3, 1.0, 1.0, 0.0, 0.0)])
    frames = _read(script, tmp_path)
    assert frames.skipped["implausible:SIM_TRUTH"] == 1, case
    assert frames.truth["utime"].tolist() == [0, 0, 100_000, 100_000]
    assert frames.truth["x"].tolist() == [0.0, 1.0, 0.1, 1.0]


def test_a_referee_state_no_referee_sends_is_dropped(script, tmp_path):
    from navbench.analysis import synthetic

    script.add(0, "REFEREE", synthetic.referee_msg(0, 2))
    bad_state = synthetic.referee_msg(10_000, 99)
    bad_since = synthetic.referee_msg(20_000, 0)
    bad_since.state_since_utime = 30_000  # a state that began after the message
    bad_fouls = synthetic.referee_msg(25_000, 0)
    bad_fouls.fouls_blue = -4
    for msg in (bad_state, bad_since, bad_fouls):
        script.add(msg.utime, "REFEREE", msg)
    halt = synthetic.referee_msg(40_000, 0)
    halt.state_since_utime = 40_000
    script.add(40_000, "REFEREE", halt)
    frames = _read(script, tmp_path)
    assert frames.skipped["implausible:REFEREE"] == 3
    assert frames.referee["game_state"].tolist() == [2, 0]


def test_messages_cut_short_or_padded_are_malformed(tmp_path):
    """The fast decoders accept exactly the declared length: a SIM_TRUTH cut inside its
    ball, or a telemetry batch with bytes after its last robot, is not a message a process sent."""
    from navbench.analysis import synthetic

    truth = synthetic.truth_msg(0, [(0, 0, 1.0, 2.0, 0.0, 0.0)]).encode()
    telemetry = synthetic.batch_msg([synthetic.telemetry_msg(0, 1, 2, "tbb", PATH)]).encode()
    with synthetic.LogWriter(tmp_path / "a.lcmlog") as log:
        log._log.write_event(0, "SIM_TRUTH", truth)
        log._log.write_event(1, "SIM_TRUTH", truth[:-8])  # robots whole, ball cut
        log._log.write_event(2, "NAV_TELEMETRY", telemetry)
        log._log.write_event(3, "NAV_TELEMETRY", telemetry + b"\0" * 40)
    with pytest.warns(UserWarning, match="malformed"):
        frames = logs.read_frames(tmp_path / "a.lcmlog")
    assert frames.skipped["malformed:SIM_TRUTH"] == 1
    assert frames.skipped["malformed:NAV_TELEMETRY"] == 1
    assert len(frames.truth) == 1 and len(frames.telemetry) == 1


def test_limits_are_the_documented_ones():
    assert plausible.POSITION_LIMIT_M == 10.0
    assert plausible.SPEED_LIMIT_MPS == 20.0
    assert list(plausible.TELEMETRY_STATES) == [0, 1, 2, 3, 4, 5]


def test_one_truth_message_follows_the_frame_rules():
    """truth_message_ok (the fuzzer's per-message check) agrees with truth_frame_mask."""
    from navbench.analysis import synthetic

    good = synthetic.truth_msg(50_000, [(0, 1, 2.0, 2.0, 0.5, 0.0), (1, 15, -9.9, 0.0, 0.0, 19.0)])
    assert plausible.truth_message_ok(good)
    for robots, utime in [
        ([(7, 0, 0.0, 0.0, 0.0, 0.0)], 0),
        ([(0, 16, 0.0, 0.0, 0.0, 0.0)], 0),
        ([(0, 0, math.nan, 0.0, 0.0, 0.0)], 0),
        ([(0, 0, 0.0, 10.5, 0.0, 0.0)], 0),
        ([(0, 0, 0.0, 0.0, 21.0, 0.0)], 0),
        ([(0, 0, 0.0, 0.0, 0.0, 0.0)], -1),
    ]:
        assert not plausible.truth_message_ok(synthetic.truth_msg(utime, robots)), (robots, utime)
    short = synthetic.truth_msg(0, [(0, 0, 0.0, 0.0, 0.0, 0.0)])
    short.num_robots = 2  # as Python decodes a negative length: fewer robots than declared
    assert not plausible.truth_message_ok(short)
