"""A demo run under hostile bus traffic (navbench fuzz) behaves exactly like a clean run.

The fuzzer starts next to ``runner.run_one`` (a separate process on the same private bus),
makes its messages, waits for the first participant to announce itself and then publishes
at least 10,000 hostile messages, at most 15 per simulator frame, on every subscribed
channel while the lockstep run goes on. The run must complete, no process may crash or
hang, every process must report what it rejected (PROCESS_STATUS counters at STOPPING),
and Tables 1-4 must equal those of a clean run of the same seed.

Socket buffers: a run's processes get 4 MB receive buffers (bus.RUN_LCM_URL). With the
default 208 kB, 2 of 5 fuzzed runs lost one datagram (a SIM_TRUTH or SYNC) and failed at
the lockstep deadline, cleanly and naming the process; see docs/reliability.md.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from navbench.analysis import logs, messages, report
from navbench.experiments import hostile, runner, session
from navbench.experiments.spec import PROCESSES, RunSpec

ROOT = Path(__file__).resolve().parents[2]
# A long demo run (1,985 frames since the scenarios realise Table 1), so that 10,000 hostile
# messages are a few per frame on top of the run's own 18 or so.
SCENARIO = ROOT / "scenarios" / "demo" / "redirected_scene1.yaml"
SEED = 3
COUNT = 10_000
# The fuzzer takes part in the lockstep under this name, so that every frame gets exactly
# per_frame() hostile messages however fast the run or the fuzzer is (navbench fuzz
# --lockstep).
PACER = "fuzz-pacer"
# Processes -> the channels they subscribe to (docs/lcm_channels.md); each must count
# undecodable input on them and only on them.
SUBSCRIBERS = {
    "sim": ("SYNC", "PROCESS_STATUS", "COMMANDS_BLUE", "COMMANDS_YELLOW", "SIM_CONTROL"),
    "planner-blue": ("VISION", "SIM_TRUTH", "PROCESS_STATUS", "NAV_TASK", "REFEREE"),
    "planner-yellow": ("VISION", "SIM_TRUTH", "PROCESS_STATUS", "NAV_TASK", "REFEREE"),
    "referee": ("SIM_TRUTH", "PROCESS_STATUS", "REFEREE_COMMAND"),
    "coach": ("SIM_TRUTH", "PROCESS_STATUS", "NAV_TELEMETRY", "REFEREE"),
}
COMPARED = ("table1", "table2", "table3", "table4")  # "planning" is wall-clock time


def _final_statuses(log_path: Path):
    """participant -> its last STOPPING/FAILED PROCESS_STATUS in the log."""
    log = logs.read_log(log_path, channels=["PROCESS_STATUS"])
    final = {}
    for msg in log.channel("PROCESS_STATUS"):
        if getattr(msg, "participant", None) is None or not hasattr(msg, "counter_names"):
            continue  # another type on PROCESS_STATUS: one of the fuzzer's
        if msg.state in (2, 3) and msg.participant != hostile.FUZZ_PARTICIPANT:
            final[msg.participant] = msg
    return final


def per_frame(clean_frames: int) -> int:
    """Hostile messages per frame that make COUNT within the frames of the clean run (the
    fuzzed run has the same frames), with a frame to spare for the READY handshake."""
    return -(-COUNT // (clean_frames - 1)) + 1


def _fuzzed_run(tmp_path: Path, name: str, channels, clean_frames: int):
    fuzz_json = tmp_path / f"{name}-fuzz.json"
    fuzzer = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "navbench",
            "fuzz",
            "--count",
            str(COUNT),
            "--rate",
            "20000",
            "--per-frame",
            str(per_frame(clean_frames)),
            "--duration-s",
            "300",
            "--seed",
            "11",
            "--wait-for-sim-s",
            "120",
            "--channels",
            ",".join(channels),
            "--lockstep",
            PACER,
            "--json",
            str(fuzz_json),
        ],
        env=dict(os.environ),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        # The fuzzer makes its messages first; the run starts once it says so.
        assert fuzzer.stdout.readline().strip() == "ready"
        result = runner.run_one(
            RunSpec(SCENARIO, "tbbes", SEED, tmp_path / name, extra_participants=(PACER,)),
            quiet=True,
        )
        _out, err = fuzzer.communicate(timeout=120)
    finally:
        if fuzzer.poll() is None:
            fuzzer.kill()
            fuzzer.wait()
    assert fuzzer.returncode == 0, err
    return result, json.loads(fuzz_json.read_text()), err


def test_fuzzed_run_completes_and_every_process_reports_its_rejections(private_bus, tmp_path):
    # Not on PROCESS_STATUS yet: the runner's manifest reader takes any decodable type
    # there for a process_status_t and raises (covered by the test below).
    channels = [c for c in hostile.CHANNEL_TYPES if c != "PROCESS_STATUS"]
    clean = runner.run_one(RunSpec(SCENARIO, "tbbes", SEED, tmp_path / "clean"), quiet=True)
    assert clean.ok, clean.reason
    fuzzed, sent, err = _fuzzed_run(tmp_path, "fuzzed", channels, clean.manifest["frames"])
    assert fuzzed.ok, fuzzed.reason

    # Every hostile message went out while the run's processes were up (READY handshake
    # and frames) and before the simulator stopped.
    assert sent["started_with_run"], sent
    assert sent["sent"] >= COUNT and not sent["sim_stopped_before_done"], (sent, err[-2000:])
    assert set(sent["by_kind"]) == set(hostile.KINDS), sent
    assert set(sent["by_channel"]) == set(channels), sent

    # No process crashed, hung or was left over.
    manifest = fuzzed.manifest
    assert manifest["leftover_pids"] == []
    assert all(code == 0 for code in manifest["exit_codes"].values()), manifest["exit_codes"]
    assert manifest["frames"] == clean.manifest["frames"]
    assert manifest["missing_truth_frames"] == 0 and manifest["recording"]["own_lost"] == 0

    # Every process reports its rejections by kind in its final PROCESS_STATUS, and only
    # on channels it subscribes to.
    final = _final_statuses(tmp_path / "fuzzed" / session.LOG_NAME)
    for name, subscribed in SUBSCRIBERS.items():
        assert name in final, f"{name} sent no STOPPING status; got {sorted(final)}"
        counters = dict(zip(final[name].counter_names, final[name].counter_values))
        undecodable = {k: v for k, v in counters.items() if k.startswith("undecodable:")}
        assert undecodable, f"{name} reports no undecodable input: {counters}"
        for kind in undecodable:
            assert kind.split(":", 1)[1] in subscribed, f"{name} counted {kind}"
        assert any(k.startswith("negative_time:") for k in counters), counters
    # The frame consumers drop every corrupt frame whole, and say so.
    for name in ("planner-blue", "coach", "referee"):
        counters = dict(zip(final[name].counter_names, final[name].counter_values))
        assert any(k.startswith("truth_") for k in counters), (name, counters)
    blue = dict(zip(final["planner-blue"].counter_names, final["planner-blue"].counter_values))
    assert any(k.startswith("vision_") for k in blue), blue

    # The hostile frames changed nothing the simulator did: same frames, same final state.
    clean_summary = json.loads((tmp_path / "clean" / "sim_summary.json").read_text())
    fuzzed_summary = json.loads((tmp_path / "fuzzed" / "sim_summary.json").read_text())
    for key in ("frames", "sim_time_s"):
        assert fuzzed_summary[key] == clean_summary[key], key


def _science(run_dir: Path) -> set:
    """Every telemetry row (with its planned samples) and every truth row the analysis
    keeps from a run's log, wall-clock planning time aside."""
    frames = logs.read_frames(run_dir / session.LOG_NAME)
    # sample_start counts the rows before: one lost row would shift every later one
    starts = frames.telemetry["sample_start"].to_numpy()
    tel = frames.telemetry.drop(columns=["planning_time_us", "sample_start"])
    rows = set()
    for start, row in zip(starts, tel.itertuples(index=False)):
        samples = frames.samples[start : start + row.num_samples]
        rows.add(("telemetry", *row, samples.tobytes()))
    rows.update(("truth", *row) for row in frames.truth.itertuples(index=False))
    return rows


def test_tables_of_a_fuzzed_run_equal_those_of_a_clean_run(private_bus, tmp_path):
    """The fuzzed run's science is the clean run's, row for row, and so are the tables:
    one clean run, one fuzzed run, no second chances. The recorder takes part in the
    lockstep and loses nothing of the run's own processes, and says so by sender."""
    clean = runner.run_one(RunSpec(SCENARIO, "tbbes", SEED, tmp_path / "clean"), quiet=True)
    assert clean.ok, clean.reason
    fuzzed, sent, _err = _fuzzed_run(
        tmp_path, "fuzzed", list(hostile.CHANNEL_TYPES), clean.manifest["frames"]
    )
    assert fuzzed.ok, fuzzed.reason
    assert sent["sent"] >= COUNT
    for result in (clean, fuzzed):
        recording = result.manifest["recording"]
        assert recording["own_lost"] == 0 and recording["problems"] == [], recording
        assert set(recording["own"]) == set(PROCESSES), recording
    # the fuzzer is a foreign sender, counted apart; the clean run has none
    assert clean.manifest["recording"]["foreign"]["senders"] == 0
    assert fuzzed.manifest["recording"]["foreign"]["messages"] >= COUNT

    reference = _science(tmp_path / "clean")
    science = _science(tmp_path / "fuzzed")
    extra, lacking = science - reference, reference - science
    assert (
        not extra
    ), f"{len(extra)} rows of the fuzzed run the clean run lacks: {sorted(extra)[:3]}"
    assert not lacking, f"the fuzzed run lacks {len(lacking)} rows of the clean run"

    # The analysis saw the hostile messages the recorder took in and dropped them itself
    # (navbench.analysis.plausible; decodable ones as implausible, the rest as malformed).
    skipped = logs.read_frames(tmp_path / "fuzzed" / session.LOG_NAME).skipped
    for channel in ("NAV_TELEMETRY", "SIM_TRUTH", "REFEREE"):
        assert skipped[f"implausible:{channel}"] > 0, skipped
        assert skipped[f"malformed:{channel}"] > 0, skipped
    clean_tables = report.build(
        [tmp_path / "clean"], tmp_path / "t-clean", jobs=1, progress=False, figures=False
    ).tables
    fuzzed_tables = report.build(
        [tmp_path / "fuzzed"], tmp_path / "t-fuzzed", jobs=1, progress=False, figures=False
    ).tables
    for name in COMPARED:
        pd.testing.assert_frame_equal(
            clean_tables[name], fuzzed_tables[name], check_exact=True, obj=name
        )


def test_generator_is_seeded_and_checks_its_arguments():
    a = hostile.Generator(5, list(hostile.CHANNEL_TYPES), hostile.KINDS)
    b = hostile.Generator(5, list(hostile.CHANNEL_TYPES), hostile.KINDS)
    for _ in range(500):
        ma, mb = a.next(), b.next()
        assert (ma.channel, ma.kind, ma.data) == (mb.channel, mb.kind, mb.data)
    gen = hostile.Generator(9, ["SIM_TRUTH"], ["truncated"])
    valid_len = len(gen.plausible("sim_truth_t").encode())
    for _ in range(100):
        assert len(gen.next().data) < valid_len
    with pytest.raises(ValueError, match="no type known"):
        hostile.Generator(1, ["NOPE"], hostile.KINDS)
    with pytest.raises(ValueError, match="unknown fuzz kind"):
        hostile.Generator(1, ["SYNC"], ["gentle"])


def test_every_value_kind_spoils_the_message():
    """A decodable hostile message is never a valid one: each carries an impossible value
    (otherwise it could legitimately change the run)."""
    types = messages.all_types()
    gen = hostile.Generator(3, list(hostile.CHANNEL_TYPES), hostile.INVALID_VALUE_KINDS)
    for _ in range(400):
        m = gen.next()
        msg = types[hostile.CHANNEL_TYPES[m.channel]].decode(m.data)
        fields = [msg, *hostile._items(msg)]
        numbers = [
            getattr(f, n) for f in fields for n in f.__slots__ if isinstance(getattr(f, n), float)
        ]
        bad_number = any(v != v or abs(v) >= hostile.FAR_M for v in numbers)
        bad_time = msg.utime < 0
        bad_id = (
            any(getattr(f, "team", 0) == hostile.UNKNOWN_TEAM for f in fields)
            or getattr(msg, "participant", "") == hostile.FUZZ_PARTICIPANT
            or any(getattr(msg, n, 0) == 99 for n in ("command", "game_state", "action"))
        )
        assert bad_number or bad_time or bad_id, (m.channel, m.kind, msg)
