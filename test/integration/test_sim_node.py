"""navbench-sim on a real, private LCM bus: handshake, lockstep, deadlines, bad input,
determinism, the delay calibration, and clean shutdown."""

from __future__ import annotations

import json
import subprocess
import sys
import time

import lcm
import pytest
from navbench import paths
from navbench.analysis import logs, loop_delay
from navbench.experiments import bus, processes, session


def scripted(name, *extra):
    return [str(paths.binary("navbench-scripted")), "--name", name, *extra]


def channel_payloads(log_path, channel):
    """Raw payload bytes of `channel`, in log order."""
    out = []
    log = lcm.EventLog(str(log_path), "r")
    while (event := log.read_next_event()) is not None:
        if event.channel == channel:
            out.append(event.data)
    log.close()
    return out


def test_handshake_and_lockstep_run(private_bus, tmp_path):
    result = session.run_session(
        tmp_path,
        ["--duration-s", "2", "--realism", "realistic"],
        [
            ("a", scripted("a", "--robots", "3")),
            ("b", scripted("b", "--team", "yellow", "--robots", "2")),
        ],
    )
    assert result.sim_summary["exit_code"] == 0
    assert result.sim_summary["frames"] == 120
    assert result.leftovers == []
    assert result.missing_frames == []
    log = logs.read_log(result.log_path)
    truth = log.channel("SIM_TRUTH")
    assert [m.frame_number for m in truth] == list(range(120))
    # every frame was acknowledged by both participants, in order
    syncs = log.channel("SYNC")
    for name in ("a", "b"):
        assert [s.frame_number for s in syncs if s.participant == name] == list(range(120))
    # both teams' robots were placed and driven
    assert {(r.team, r.id) for r in truth[-1].robots} == {(0, 0), (0, 1), (0, 2), (1, 0), (1, 1)}
    moved = [r for r in truth[-1].robots if abs(r.vx) + abs(r.vy) > 0.1]
    assert moved, "no robot moved under the scripted commands"
    # vision starts once its latency worth of history exists, then comes every frame
    vision = log.channel("VISION")
    assert 110 <= len(vision) < 120
    # realistic preset: stamped capture = sent - 10 ms of processing
    assert all(v.utime - v.capture_utime == 10000 for v in vision)


def test_late_participant_fails_the_run_with_its_name(private_bus, tmp_path):
    with pytest.raises(processes.ProcessFailure) as failure:
        session.run_session(
            tmp_path,
            ["--duration-s", "5", "--deadline-ms", "500"],
            [
                ("prompt", scripted("prompt")),
                ("slowpoke", scripted("slowpoke", "--pattern", "idle", "--stall-at-frame", "30")),
            ],
            timeout_s=60,
        )
    message = str(failure.value)
    assert "slowpoke missed the 500 ms deadline for frame 30" in message
    assert "prompt" not in message.split("missed")[0]
    summary = json.loads((tmp_path / "sim_summary.json").read_text())
    assert summary["exit_code"] == 3
    # the log is closed properly and readable up to the failure
    truth = logs.read_log(tmp_path / session.LOG_NAME).channel("SIM_TRUTH")
    assert truth[-1].frame_number == 30


def test_missing_participant_is_named_at_the_handshake(private_bus, tmp_path):
    with pytest.raises(processes.ProcessFailure) as failure:
        session.run_session(
            tmp_path,
            ["--duration-s", "1", "--ready-timeout-s", "1", "--participants", "a,ghost"],
            [("a", scripted("a"))],
            timeout_s=30,
        )
    assert "ghost" in str(failure.value)


def test_bad_input_is_rejected_counted_and_survived(private_bus, tmp_path):
    result = session.run_session(
        tmp_path,
        ["--duration-s", "1", "--realism", "none"],
        [("a", scripted("a", "--robots", "2", "--inject-bad-input-at-frame", "10"))],
    )
    rejected = result.sim_summary["rejected"]
    assert rejected == {
        "undecodable:COMMANDS_BLUE": 1,
        "undecodable:SIM_CONTROL": 1,
        "not_finite": 1,
        "unknown_robot": 1,
        "robot_not_on_field": 1,
        "team_mismatch": 1,
    }
    assert result.sim_summary["frames"] == 60
    stderr = (tmp_path / "sim.stderr").read_text()
    # reported once per kind, with what and where
    assert stderr.count("[not_finite]") == 1
    assert "COMMANDS_BLUE robot 0" in stderr


def test_same_seed_gives_identical_truth_stream(private_bus, tmp_path):
    def run(name, seed):
        result = session.run_session(
            tmp_path / name,
            ["--duration-s", "3", "--realism", "realistic", "--seed", str(seed)],
            [
                ("a", scripted("a", "--robots", "6")),
                ("b", scripted("b", "--team", "yellow", "--robots", "6")),
            ],
        )
        return (
            channel_payloads(result.log_path, "SIM_TRUTH"),
            channel_payloads(result.log_path, "VISION"),
        )

    truth1, vision1 = run("one", 7)
    truth2, vision2 = run("two", 7)
    assert len(truth1) == 180
    assert truth1 == truth2
    assert vision1 == vision2
    _, vision3 = run("three", 8)
    assert vision3 != vision1, "the seed does not reach the sensor noise"


def test_calibrated_loop_delay_is_the_thesis_value(private_bus, tmp_path):
    done = subprocess.run(
        [sys.executable, "-m", "navbench", "calibrate-delay", "--json", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        check=True,
        timeout=300,
    )
    report = json.loads(done.stdout)
    assert report["repetitions"] == 30
    assert abs(report["delay_mean_s"] - 0.082) <= 0.01
    assert report["delay_std_s"] < 0.01


def _ramp_position(t, centre, half_width):
    """Position under a unit triangle speed pulse (the integral of the pulse)."""
    start, w = centre - half_width, half_width
    if t < start:
        return 0.0
    if t < centre:
        return (t - start) ** 2 / (2 * w)
    if t < centre + w:
        return w - (centre + w - t) ** 2 / (2 * w)
    return w


def test_square_wave_delay_hand_case():
    """Two repetitions by hand: the last full-speed commands are at 1.0 s and 2.0 s, and
    the speed pulses peak at 1.1 s and 2.05 s, so the delays are 0.1 s and 0.05 s."""
    import pandas as pd

    commands = pd.DataFrame(
        {
            "t_s": [0.9, 1.0, 1.1, 1.9, 2.0, 2.1],
            "vx": [1.0, 1.0, 0.0, 1.0, 1.0, 0.0],
            "vy": [0.0] * 6,
        }
    )
    t = [
        0.8 + 0.005 * i for i in range(360)
    ]  # dense frames: the hinge fit is exact but for rounding within a frame of the corner
    x = [_ramp_position(ti, 1.1, 0.2) + _ramp_position(ti, 2.05, 0.2) for ti in t]
    vision = pd.DataFrame(
        {"frame": range(len(t)), "t_s": t, "capture_t_s": t, "x": x, "y": [0.0] * len(t)}
    )
    result = loop_delay.square_wave_delays(commands, vision, half_period_s=0.25)
    assert result.delays_s == pytest.approx([0.1, 0.05], abs=0.002)
    assert result.mean_s == pytest.approx(0.075, abs=0.002)


def test_process_group_kills_what_ignores_sigint(tmp_path):
    with processes.ProcessGroup(tmp_path) as group:
        group.start("stubborn", ["sh", "-c", "trap '' INT; sleep 60 & wait"])
        codes = group.stop_all(grace_s=0.3)
        assert codes["stubborn"] is not None
        assert group.leftovers() == []


def test_process_group_leaves_no_orphan_of_the_lcm_logger_wrapper(private_bus, tmp_path):
    wrapper = paths.repo_root() / ".venv" / "bin" / "lcm-logger"
    if not wrapper.exists():
        pytest.skip("no .venv lcm-logger wrapper here")
    with processes.ProcessGroup(tmp_path) as group:
        group.start("wrapped", [str(wrapper), "-q", "-f", str(tmp_path / "x.lcmlog")])
        deadline = time.monotonic() + 20
        while not (tmp_path / "x.lcmlog").exists() and time.monotonic() < deadline:
            time.sleep(0.02)  # the real lcm-logger, started through the wrapper, is up
        group.stop_all(grace_s=1.0)
        assert group.leftovers() == []


def test_we_are_on_a_private_bus(private_bus):
    assert bus.interfaces() == ["lo"]


def test_realtime_mode_runs_without_waiting_for_participants(private_bus, tmp_path):
    result = session.run_session(
        tmp_path,
        ["--realtime", "--duration-s", "0.5", "--realism", "none"],
        [("a", scripted("a", "--robots", "1"))],
        timeout_s=60,
    )
    assert result.sim_summary["exit_code"] == 0
    assert result.sim_summary["frames"] == 30
    assert result.leftovers == []


def test_realtime_mode_ignores_syncs_and_still_counts_bad_input(private_bus, tmp_path):
    # The participant syncs under a name the simulator does not know, as every hand-started
    # process does on a real-time bus: no rejection for that, but the bad input counts.
    result = session.run_session(
        tmp_path,
        ["--realtime", "--duration-s", "1", "--realism", "none"],
        [("a", scripted("stranger", "--robots", "2", "--inject-bad-input-at-frame", "10"))],
        timeout_s=60,
    )
    assert result.sim_summary["exit_code"] == 0
    rejected = result.sim_summary["rejected"]
    assert "sync_unknown_participant" not in rejected
    assert rejected["not_finite"] == 1 and rejected["team_mismatch"] == 1
