"""navbench-referee as a program: its command line, bad input live on a private bus and in
--replay (one line per kind, counted, never a crash), and REFEREE_COMMAND handling."""

from __future__ import annotations

import json
import math
import subprocess
import time

import lcm
import pytest
from navbench import paths
from navbench.experiments import processes

PROGRAM = "navbench-referee"


def referee(*args, timeout=60):
    return subprocess.run(
        [str(paths.binary(PROGRAM)), *args], capture_output=True, text=True, timeout=timeout
    )


def nbmsg():
    import nbmsg as types  # generated LCM Python types (build/python)

    return types


def truth(frame, robots, utime=None):
    """A sim_truth_t at 60 Hz; robots are (team, id, x, y, vx, vy)."""
    t = nbmsg()
    msg = t.sim_truth_t()
    msg.utime = round(frame * 1e6 / 60) if utime is None else utime
    msg.frame_number = frame
    for team, robot_id, x, y, vx, vy in robots:
        r = t.robot_state_t()
        r.team, r.id, r.x, r.y, r.vx, r.vy = team, robot_id, x, y, vx, vy
        msg.robots.append(r)
    msg.num_robots = len(msg.robots)
    msg.ball = t.ball_state_t()
    return msg


def command(utime, value):
    msg = nbmsg().referee_command_t()
    msg.utime, msg.command = utime, value
    return msg


def rejected_lines(stderr):
    return [line for line in stderr.splitlines() if "rejected input [" in line]


# ---------------------------------------------------------------------------- usage


def test_help_lists_every_option():
    done = referee("--help")
    assert done.returncode == 0
    for option in (
        "--input",
        "--division",
        "--config",
        "--participant-name",
        "--replay",
        "--json-lines",
        "--out",
    ):
        assert option in done.stdout


@pytest.mark.parametrize(
    "args, message",
    [
        (["--input", "radar"], "--input must be truth or vision, got 'radar'"),
        (["--division", "C"], "C"),
        (["--json-lines"], "--json-lines and --out need --replay LOG"),
        (["--replay", "/nonexistent.lcmlog"], "/nonexistent.lcmlog: no such log"),
        (["--bogus"], "unknown option '--bogus'"),
    ],
)
def test_misuse_is_one_clear_line_and_exit_1(args, message):
    done = referee(*args)
    assert done.returncode == 1
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{PROGRAM}: error:") and message in lines[0]


def test_bad_config_names_the_key_and_the_file(tmp_path):
    config = tmp_path / "ref.yaml"
    config.write_text("rules:\n  bot_crash:\n    crash_sped_mps: 1.0\n")
    done = referee("--config", str(config), "--replay", str(tmp_path / "none.lcmlog"))
    assert done.returncode == 1
    assert f"{config}:3: rules.bot_crash.crash_sped_mps: unknown key" in done.stderr


def test_not_a_log_and_empty_log_are_errors(tmp_path):
    empty = tmp_path / "empty.lcmlog"
    empty.write_bytes(b"")
    junk = tmp_path / "junk.lcmlog"
    junk.write_bytes(b"this is not an LCM log at all" * 10)
    assert "the log is empty" in referee("--replay", str(empty)).stderr
    done = referee("--replay", str(junk))
    assert done.returncode == 1
    assert "no LCM event could be read" in done.stderr


# ---------------------------------------------------------------------------- replay


def write_log(path, events):
    """events: (channel, message or raw bytes), written in order with made-up receive times."""
    log = lcm.EventLog(str(path), "w", overwrite=True)
    for i, (channel, msg) in enumerate(events):
        data = msg if isinstance(msg, bytes) else msg.encode()
        log.write_event(1000 * i, channel, data)
    log.close()


def test_replay_reports_each_kind_of_bad_input_once_and_keeps_judging(tmp_path):
    t = nbmsg()
    blue, yellow = t.team_t.BLUE, t.team_t.YELLOW
    events = [("REFEREE_COMMAND", command(100_000, t.referee_command_t.COMMAND_STOP))]
    # blue 0 reports 2 m/s through a STOP: too fast once the 2 s grace and 0.3 s are over
    # (it stays at the centre: the referee judges the reported velocity, not the path)
    for k in range(240):
        robots = [(blue, 0, 0.0, 0.0, 2.0, 0.0), (yellow, 1, 2.0, 2.0, 0.0, 0.0)]
        if k == 10:
            robots.append((blue, 42, 0.0, 0.0, 0.0, 0.0))  # unknown robot id
            robots.append((7, 1, 0.0, 0.0, 0.0, 0.0))  # unknown team
        if k == 11:
            robots[1] = (yellow, 1, math.nan, 2.0, 0.0, 0.0)  # NaN state
        if k == 12:
            robots[1] = (yellow, 1, 2.0, 2.0, math.inf, 0.0)  # infinite velocity
        events.append(("SIM_TRUTH", truth(k, robots)))
        if k == 20:
            events.append(("SIM_TRUTH", b"\x01\x02\x03 not a sim_truth_t"))  # malformed
            events.append(("REFEREE_COMMAND", command(400_000, 9)))  # unknown command
            events.append(("SIM_TRUTH", truth(5, robots)))  # time went back
    log = tmp_path / "bad.lcmlog"
    write_log(log, events)
    done = referee("--replay", str(log), "--json-lines")
    assert done.returncode == 0, done.stderr
    kinds = {
        "unknown_robot",
        "unknown_team",
        "not_finite_position",
        "not_finite_velocity",
        "undecodable:SIM_TRUTH",
        "unknown_command",
        "time_went_backwards",
    }
    lines = rejected_lines(done.stderr)
    assert sorted(line.split("[")[1].split("]")[0] for line in lines) == sorted(kinds)
    # each line says what and where
    assert any(
        "SIM_TRUTH frame 10" in line and "blue robot id 42 is outside 0..10" in line
        for line in lines
    )
    assert any(
        "SIM_TRUTH frame 11" in line and "yellow robot 1 non-finite position" in line
        for line in lines
    )
    for kind in kinds:
        assert f"rejected {kind}: 1" in done.stderr
    events_out = [json.loads(line) for line in done.stdout.splitlines()]
    assert [e["type"] for e in events_out] == ["BOT_TOO_FAST_IN_STOP"]
    event = events_out[0]
    assert event["violator"] == {"team": "blue", "id": 0}
    assert event["speed_mps"] == pytest.approx(2.0)
    # The grace is strict: the first frame more than 2 s after the STOP (0.1 s) is frame
    # 127 (2.1167 s), where the violation starts; it must then last more than 0.3 s, which
    # frame 146 (2.4333 s) is the first to exceed.
    assert event["utime"] == round(146 * 1e6 / 60)


def test_halt_motion_through_a_logged_command(tmp_path):
    t = nbmsg()
    events = [("REFEREE_COMMAND", command(0, t.referee_command_t.COMMAND_HALT))]
    for k in range(200):
        events.append(
            ("SIM_TRUTH", truth(k, [(t.team_t.YELLOW, 2, 1.0 + 0.5 * k / 60, 0.0, 0.5, 0.0)]))
        )
    log = tmp_path / "halt.lcmlog"
    write_log(log, events)
    done = referee("--replay", str(log))
    assert done.returncode == 0
    lines = done.stdout.splitlines()
    assert len(lines) == 1 and "HALT_MOTION by yellow violator yellow/2" in lines[0]
    assert "speed 0.500 m/s" in lines[0]


# ---------------------------------------------------------------------------- live


def test_live_bad_input_is_counted_in_process_status_and_never_a_crash(private_bus, tmp_path):
    t = nbmsg()
    seen = {"status": [], "sync": [], "referee": []}
    lc = lcm.LCM(private_bus)
    lc.subscribe("PROCESS_STATUS", lambda c, d: seen["status"].append(t.process_status_t.decode(d)))
    lc.subscribe("SYNC", lambda c, d: seen["sync"].append(t.sync_t.decode(d)))
    lc.subscribe("REFEREE", lambda c, d: seen["referee"].append(t.referee_state_t.decode(d)))

    def pump(until, timeout_s=20.0):
        deadline = time.monotonic() + timeout_s
        while not until():
            assert time.monotonic() < deadline, "timed out waiting for the referee"
            lc.handle_timeout(50)

    with processes.ProcessGroup(tmp_path, lcm_url=private_bus) as group:
        proc = group.start("referee", [str(paths.binary(PROGRAM)), "--participant-name", "ref"])
        pump(
            lambda: any(s.participant == "ref" and s.state == s.STATE_READY for s in seen["status"])
        )
        blue = t.team_t.BLUE
        lc.publish("SIM_TRUTH", truth(0, [(blue, 0, 0.0, 0.0, 0.0, 0.0)]).encode())
        lc.publish("SIM_TRUTH", b"garbage")
        lc.publish(
            "SIM_TRUTH",
            truth(
                1,
                [
                    (blue, 0, 0.0, 0.0, 0.0, 0.0),
                    (blue, 99, 1.0, 1.0, 0.0, 0.0),
                    (t.team_t.YELLOW, 3, math.nan, 0.0, 0.0, 0.0),
                ],
            ).encode(),
        )
        lc.publish("REFEREE_COMMAND", b"\x00")
        lc.publish("REFEREE_COMMAND", command(20_000, t.referee_command_t.COMMAND_STOP).encode())
        lc.publish("SIM_TRUTH", truth(2, [(blue, 0, 0.0, 0.0, 0.0, 0.0)]).encode())
        # Frame 1 carries impossible robots: the lockstep layer drops it whole (no SYNC, no
        # judgement; node/validate.hpp), so a corrupt frame can never move the lockstep.
        pump(lambda: len(seen["sync"]) == 2)
        stop = t.process_status_t()
        stop.participant, stop.state, stop.detail = "sim", stop.STATE_STOPPING, "done"
        lc.publish("PROCESS_STATUS", stop.encode())
        assert proc.popen.wait(timeout=20) == 0
        pump(
            lambda: any(
                s.participant == "ref" and s.state == s.STATE_STOPPING for s in seen["status"]
            )
        )
    assert [s.frame_number for s in seen["sync"]] == [0, 2]
    assert all(s.participant == "ref" for s in seen["sync"])
    # REFEREE every handled frame, before its SYNC; the STOP applied before frame 2
    assert [r.utime for r in seen["referee"]] == [0, 33333]
    assert [r.game_state for r in seen["referee"]] == [2, 1]
    assert seen["referee"][-1].command_counter == 1
    final = [s for s in seen["status"] if s.participant == "ref" and s.state == s.STATE_STOPPING][
        -1
    ]
    counters = dict(zip(final.counter_names, final.counter_values))
    assert counters == {
        "undecodable:SIM_TRUTH": 1,
        "undecodable:REFEREE_COMMAND": 1,
        "truth_unknown_robot": 1,
    }
    stderr = (tmp_path / "referee.stderr").read_text()
    assert len(rejected_lines(stderr)) == 3
    assert "SIM_TRUTH robot id 99 is outside 0..15" in stderr
