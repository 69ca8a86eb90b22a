"""Golden replay cases for navbench-referee (issue 4). Each case makes a small log with the
simulator, scripted participants and the live referee in lockstep, then judges the log
offline with `navbench-referee --replay LOG --json-lines` and checks the events against
the truth of the run. Every case also checks that the live referee's GAME_EVENTs (logged)
equal the replay's."""

from __future__ import annotations

import json
import math
import subprocess

import pytest
from navbench import paths
from navbench.analysis import logs
from navbench.experiments import session

# Division B blue defense area: x in [-4.5, -3.5], |y| <= 1 (docs/referee.md).
BLUE_AREA_FRONT_X_M = -3.5
ROBOT_RADIUS_M = 0.09
FRAME_S = 1.0 / 60.0


def scripted(name, *extra):
    return [str(paths.binary("navbench-scripted")), "--name", name, *extra]


def constant(name, team, position, velocity):
    """One robot placed at `position` "X:Y" and driven at `velocity` "VX:VY" from 0.5 s."""
    return (
        name,
        scripted(
            name,
            "--team",
            team,
            "--pattern",
            "constant",
            f"--positions={position}",
            f"--velocities={velocity}",
        ),
    )


def live_referee(name="referee", input_mode="truth"):
    return (
        name,
        [str(paths.binary("navbench-referee")), "--participant-name", name, "--input", input_mode],
    )


def log_gaps(log_path, frames):
    """What the log lacks of a complete run: the live-versus-replay comparison needs it all."""
    log = logs.read_log(log_path, ["SIM_TRUTH", "VISION", "REFEREE"])
    gaps = []
    if [m.frame_number for m in log.channel("SIM_TRUTH")] != list(range(frames)):
        gaps.append("SIM_TRUTH")
    vision = [m.frame_number for m in log.channel("VISION")]
    if vision != list(range(len(vision))):
        gaps.append("VISION")
    if len(log.channel("REFEREE")) != frames:
        gaps.append("REFEREE")
    return gaps


def run_case(tmp_path, duration_s, participants, realism="realistic", input_mode="truth"):
    result = session.run_session(
        tmp_path / "run",
        ["--duration-s", str(duration_s), "--realism", realism, "--seed", "3"],
        [*participants, live_referee(input_mode=input_mode)],
        timeout_s=300,
    )
    assert result.sim_summary["exit_code"] == 0
    # The referee judged what it was sent; the replay can match it only on a whole log.
    assert log_gaps(result.log_path, result.sim_summary["frames"]) == []
    return result


def replay(log_path, *extra, check=True):
    done = subprocess.run(
        [str(paths.binary("navbench-referee")), "--replay", str(log_path), "--json-lines", *extra],
        capture_output=True,
        text=True,
        timeout=120,
    )
    if check:
        assert done.returncode == 0, done.stderr
    return [json.loads(line) for line in done.stdout.splitlines()], done


def _robot(team, robot_id):
    if robot_id < 0:
        return None
    return {"team": "blue" if team == 0 else "yellow", "id": robot_id}


EVENT_TYPES = [
    "BOT_CRASH_UNIQUE",
    "BOT_CRASH_DRAWN",
    "DEFENSE_AREA_INVASION",
    "ATTACKER_TOO_CLOSE_TO_DEFENSE_AREA",
    "BOT_TOO_FAST_IN_STOP",
    "HALT_MOTION",
]


def logged_events(log_path):
    """The logged game_event_t messages in the schema of --json-lines (judge.cpp toJson)."""
    out = []
    for m in logs.read_log(log_path, ["GAME_EVENT"]).channel("GAME_EVENT"):
        out.append(
            {
                "utime": m.utime,
                "t_s": m.utime * 1e-6,
                "type": EVENT_TYPES[m.type],
                "by_team": {0: "blue", 1: "yellow"}.get(m.by_team),
                "violator": _robot(m.violator_team, m.violator_id),
                "victim": _robot(m.victim_team, m.victim_id),
                "x_m": m.x,
                "y_m": m.y,
                "crash_speed_mps": m.crash_speed,
                "speed_diff_mps": m.speed_diff,
                "crash_angle_rad": m.crash_angle,
                "invasion_depth_m": m.invasion_depth,
                "fully_inside": bool(m.fully_inside),
                "speed_mps": m.speed,
            }
        )
    return out


def assert_live_equals_replay(result, replayed):
    live = logged_events(result.log_path)
    assert len(live) == len(replayed)
    for a, b in zip(live, (dict(e) for e in replayed)):
        # t_s is printed from utime by both sides; compare it to the microsecond
        assert a.pop("t_s") == pytest.approx(b.pop("t_s"), abs=1e-6)
        assert a == b  # every double bit-identical: same messages, same code


def truth_by_utime(log_path):
    return {m.utime: m for m in logs.read_log(log_path, ["SIM_TRUTH"]).channel("SIM_TRUTH")}


# ---------------------------------------------------------------------------- head-on


def head_on(tmp_path, input_mode="truth"):
    # y = 1 m keeps the ball (at the centre spot) out of the way. Starting 1.52 m from the
    # middle puts the impact inside a frame: the first frame in contact already shows the
    # bounce (0.78 m/s), so only the approach velocities give the crash its 4 m/s.
    return run_case(
        tmp_path,
        4.0,
        [constant("b", "blue", "-1.52:1", "2:0"), constant("y", "yellow", "1.52:1", "-2:0")],
        input_mode=input_mode,
    )


def test_head_on_at_2_mps_each_gives_one_crash_near_4_mps(private_bus, tmp_path):
    result = head_on(tmp_path)
    events, _ = replay(result.log_path)
    crashes = [e for e in events if e["type"].startswith("BOT_CRASH")]
    assert len(crashes) == 1, events
    assert events == crashes
    crash = crashes[0]
    # Truth mode: the robots cruise at exactly the commanded 2 m/s (the force controller
    # tracks it to ~1e-3 m/s), and the crash is judged with the approach velocities of
    # the frame before contact, in which nothing but the commands acts on them. 0.05 m/s
    # leaves room only for a contact resolved partly within that frame.
    assert crash["crash_speed_mps"] == pytest.approx(4.0, abs=0.05)
    # equal speeds: drawn, both teams charged, location between the two robots
    assert crash["type"] == "BOT_CRASH_DRAWN"
    assert crash["by_team"] is None
    assert crash["speed_diff_mps"] < 0.3
    assert crash["crash_angle_rad"] == pytest.approx(math.pi, abs=0.01)
    assert crash["x_m"] == pytest.approx(0.0, abs=0.05)
    assert crash["y_m"] == pytest.approx(1.0, abs=0.01)
    # the event's frame really is a contact frame of the truth
    truth = truth_by_utime(result.log_path)[crash["utime"]]
    a, b = truth.robots
    assert math.hypot(a.x - b.x, a.y - b.y) <= 0.198
    # ... and in it the robots have already bounced: the current velocities alone would
    # give no foul
    assert abs(a.vx - b.vx) < 1.5
    assert_live_equals_replay(result, events)


def test_head_on_judged_from_vision(private_bus, tmp_path):
    result = head_on(tmp_path, input_mode="vision")
    events, _ = replay(result.log_path, "--input", "vision")
    assert [e["type"] for e in events] == ["BOT_CRASH_DRAWN"]
    # Vision mode: the filter estimates the velocity from 1.3 mm noisy positions; its
    # velocity error stays below 0.2 m/s per robot (vision_filter_test), so 0.25 m/s
    # covers the relative speed with margin.
    assert events[0]["crash_speed_mps"] == pytest.approx(4.0, abs=0.25)
    assert_live_equals_replay(result, events)
    # the same log judged from truth finds the same crash, stamped earlier: vision frames
    # are stamped 25 ms after the moment they show (35 ms latency, 10 ms processing)
    truth_events, _ = replay(result.log_path)
    assert len(truth_events) == 1
    lag_s = events[0]["t_s"] - truth_events[0]["t_s"]
    assert 0.0 <= lag_s <= 0.025 + 2 * FRAME_S


# ---------------------------------------------------------------------------- graze


def test_graze_at_1_mps_gives_no_event(private_bus, tmp_path):
    # Both robots drive at 1 m/s on lanes 0.19 m apart: the centres come within the
    # contact distance (0.198 m) without the bodies touching (0.18 m), and the speed along
    # the line between the centres stays far below 1.5 m/s although the relative speed
    # is 2 m/s.
    result = run_case(
        tmp_path,
        4.0,
        [constant("b", "blue", "-1.5:1", "1:0"), constant("y", "yellow", "1.5:1.19", "-1:0")],
    )
    closest_m = min(
        math.hypot(m.robots[0].x - m.robots[1].x, m.robots[0].y - m.robots[1].y)
        for m in truth_by_utime(result.log_path).values()
        if len(m.robots) == 2
    )
    assert 0.18 < closest_m <= 0.198, "the graze must enter the referee's contact band"
    for input_mode in ("truth", "vision"):
        events, _ = replay(result.log_path, "--input", input_mode)
        assert events == [], (input_mode, events)
    assert logged_events(result.log_path) == []


# ---------------------------------------------------------------------------- invasion


def blue_area_depth_m(x_m, y_m):
    """max(0, e + R) against the blue area, for a robot near its front edge (|y| < 1 - R)."""
    e_m = BLUE_AREA_FRONT_X_M - x_m
    assert abs(y_m) < 1.0 - ROBOT_RADIUS_M
    return max(0.0, e_m + ROBOT_RADIUS_M)


@pytest.mark.parametrize("input_mode", ["truth", "vision"])
def test_robot_parked_half_inside_for_5_s_is_counted_at_0_2_and_4_s(
    private_bus, tmp_path, input_mode
):
    # centre on the area's front edge: half the robot inside, depth R = 0.09 m
    result = run_case(
        tmp_path, 5.0 + FRAME_S, [constant("b", "blue", "-3.5:0", "0:0")], input_mode=input_mode
    )
    truth = truth_by_utime(result.log_path)
    arrival_utime = min(u for u, m in truth.items() if m.robots)
    events, _ = replay(result.log_path, "--input", input_mode)
    assert [e["type"] for e in events] == ["DEFENSE_AREA_INVASION"] * 3, events
    assert all(e["violator"] == {"team": "blue", "id": 0} for e in events)
    since_s = [(e["utime"] - arrival_utime) * 1e-6 for e in events]
    if input_mode == "truth":
        assert since_s == pytest.approx([0.0, 2.0, 4.0], abs=1e-4)
    else:
        # vision first shows the robot one latency after it arrives, stamped 25 ms late;
        # the recount is on the vision clock, so 0, 2, 4 s after that first sight
        first_s = since_s[0]
        assert 0.0 < first_s <= 0.035 + 2 * FRAME_S
        assert [s - first_s for s in since_s] == pytest.approx([0.0, 2.0, 4.0], abs=1e-3)
    for event in events:
        robot = truth[max(u for u in truth if u <= event["utime"])].robots[0]
        assert event["invasion_depth_m"] == pytest.approx(
            blue_area_depth_m(robot.x, robot.y), abs=0.005
        )
        assert event["invasion_depth_m"] == pytest.approx(0.09, abs=0.005)
        assert event["fully_inside"] is False
    assert_live_equals_replay(result, events)


# ---------------------------------------------------------------------------- clean


def test_clean_run_gives_no_events(private_bus, tmp_path):
    result = run_case(
        tmp_path,
        3.0,
        [
            ("b", scripted("b", "--robots", "1")),
            ("y", scripted("y", "--team", "yellow", "--robots", "1")),
        ],
    )
    truth = list(truth_by_utime(result.log_path).values())
    assert any(abs(r.vx) + abs(r.vy) > 0.5 for m in truth for r in m.robots), "nobody moved"
    for input_mode in ("truth", "vision"):
        events, done = replay(result.log_path, "--input", input_mode)
        assert events == [], (input_mode, events)
        assert "warning" not in done.stderr
    assert logged_events(result.log_path) == []


# ---------------------------------------------------------------------------- --out


def test_out_log_carries_the_same_events_and_states_as_the_live_run(private_bus, tmp_path):
    result = head_on(tmp_path)
    out_path = tmp_path / "judged.lcmlog"
    events, done = replay(result.log_path, "--out", str(out_path))
    assert "replaced" in done.stderr  # the live referee's own events were dropped first
    live = logs.read_log(result.log_path)
    judged = logs.read_log(out_path)
    assert [m.encode() for m in judged.channel("GAME_EVENT")] == [
        m.encode() for m in live.channel("GAME_EVENT")
    ]
    assert [m.encode() for m in judged.channel("REFEREE")] == [
        m.encode() for m in live.channel("REFEREE")
    ]
    assert len(judged.channel("REFEREE")) == len(judged.channel("SIM_TRUTH"))
    # each GAME_EVENT sits right after the SIM_TRUTH frame it judges
    order = []
    import lcm

    reader = lcm.EventLog(str(out_path), "r")
    while (event := reader.read_next_event()) is not None:
        order.append(event.channel)
    reader.close()
    at = order.index("GAME_EVENT")
    assert order[at - 1] == "SIM_TRUTH" and order[at + 1] == "REFEREE"
    # replaying the judged log again gives the same events (its GAME_EVENTs are replaced)
    again, _ = replay(out_path)
    assert again == events


# ---------------------------------------------------------------------------- truncated


def event_boundaries(log_path):
    """Byte offsets at which the log's events start, and its end."""
    import lcm

    offsets = [0]
    reader = lcm.EventLog(str(log_path), "r")
    while (event := reader.read_next_event()) is not None:
        # sync word, event number, timestamp, channel length, data length, channel, data
        offsets.append(offsets[-1] + 28 + len(event.channel.encode()) + len(event.data))
    reader.close()
    return offsets


def test_truncated_log_gives_the_events_up_to_the_cut_and_a_warning(private_bus, tmp_path):
    result = head_on(tmp_path)
    full, _ = replay(result.log_path)
    assert len(full) == 1
    data = result.log_path.read_bytes()
    boundaries = event_boundaries(result.log_path)
    assert boundaries[-1] == len(data)
    for fraction in (0.5, 0.25):
        # cut in the middle of the event that holds this fraction of the file
        end = next(b for b in boundaries if b > len(data) * fraction)
        start = boundaries[boundaries.index(end) - 1]
        cut = tmp_path / f"cut_{fraction}.lcmlog"
        cut.write_bytes(data[: (start + end) // 2])
        events, done = replay(cut)
        assert done.returncode == 0
        assert "warning" in done.stderr and "truncated" in done.stderr, done.stderr
        warnings_printed = [line for line in done.stderr.splitlines() if "warning" in line]
        assert len(warnings_printed) == 1, done.stderr
        with pytest.warns(UserWarning):
            last_utime = max(
                m.utime for m in logs.read_log(cut, ["SIM_TRUTH"]).channel("SIM_TRUTH")
            )
        assert events == [e for e in full if e["utime"] <= last_utime]
    # the crash (at ~1.6 s of 4 s) is before the middle and after the first quarter
    assert len(replay(tmp_path / "cut_0.5.lcmlog")[0]) == 1
    assert replay(tmp_path / "cut_0.25.lcmlog")[0] == []
