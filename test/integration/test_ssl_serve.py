"""`navbench serve-ssl` end to end on a private network namespace: a small team AI of the
tests' own (team_ai.py: protobuf over UDP, no LCM) drives a robot to the three targets of
scenarios/e2e/three_tasks.yaml, which it learns from the coach's NavbenchTaskList; the run's
tables count the three tasks. The same team AI first sends hostile packets to every
gateway port: each kind is counted and printed once, and the run goes on.

Then the run's log goes through `navbench convert --to ssl` and back `--to lcm`: the same
VISION frames; the converted log has no SIM_TRUTH, and `navbench tables` and
`navbench-referee --replay --input vision` say so and measure what vision allows."""

from __future__ import annotations

import csv
import gzip
import json
import subprocess
import sys
from pathlib import Path

import pytest
from navbench import paths
from navbench.analysis import logs

SCENARIO = paths.repo_root() / "scenarios" / "e2e" / "three_tasks.yaml"
HERE = Path(__file__).parent
NAVBENCH = [sys.executable, "-m", "navbench"]
# the team AI's own guard; the run ends when the coach is done
TEAM_AI_SECONDS = "150"


@pytest.fixture(scope="module")
def served(tmp_path_factory):
    """(run directory, the team AI's summary, serve-ssl's stderr)."""
    out = tmp_path_factory.mktemp("serve-ssl")
    team_ai = subprocess.Popen(
        [sys.executable, str(HERE / "team_ai.py"), "--seconds", TEAM_AI_SECONDS, "--hostile"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        serve = subprocess.run(
            [*NAVBENCH, "serve-ssl", "--scenario", str(SCENARIO), "--out", str(out)],
            capture_output=True,
            text=True,
            timeout=300,
        )
    finally:
        try:
            ai_out, ai_err = team_ai.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            team_ai.kill()
            ai_out, ai_err = team_ai.communicate()
    assert serve.returncode == 0, serve.stderr[-3000:]
    assert team_ai.returncode == 0, ai_err[-2000:]
    return out, json.loads(ai_out), serve.stderr


def test_a_team_ai_plays_the_scenario_and_the_tables_count_its_tasks(private_bus, served):
    out, ai, _ = served
    assert ai["done"] and ai["task_lists"] > 0 and ai["commands"] > 0 and ai["answers"] > 0
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["status"] == "ok", manifest["reason"]
    assert manifest["coach"]["finished"] == 3, manifest["coach"]
    tables = subprocess.run(
        [*NAVBENCH, "tables", str(out), "--json", "--out", str(out / "tables")],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert tables.returncode == 0, tables.stderr[-3000:]
    rows = list(csv.DictReader((out / "tables" / "tasks.csv").open()))
    assert [r["outcome"] for r in rows] == ["finish"] * 3, rows
    assert all(r["strategy"] == "team-ai" for r in rows)
    # time, speed, collisions and invasions need only the sim's truth and the referee
    for r in rows:
        assert float(r["total_time_s"]) > 0 and float(r["avg_speed_mps"]) > 0, r
        assert r["collisions"] == "0" and r["invasions"] == "0", r
        # the planner's telemetry is not there: what needs it is empty
        assert r["n_cycles"] == "0" and r["rmse_time_s"] in ("", "nan"), r


def test_hostile_packets_on_every_port_are_counted_once_per_kind(private_bus, served):
    out, ai, serve_stderr = served
    assert ai["hostile_sent"] == 13
    gateway = json.loads((out / "gateway_summary.json").read_text())
    rejected = gateway["rejected"]
    for kind in (
        "robot_control:undecodable",
        "simulator_command:undecodable",
        "robot_control:wrong_type",
        "robot_control:unknown_robot",
        "robot_control:not_finite",
        "robot_control:too_fast",
        "simulator_command:outside_field",
    ):
        assert rejected.get(kind, 0) >= 1, (kind, rejected)
    stderr = (out / "ssl-gateway.stderr").read_text()
    for kind in rejected:
        # one message per kind, however many packets of it came
        assert stderr.count(kind) <= 2, (kind, stderr[-2000:])


def test_convert_to_ssl_and_back_gives_the_same_frames(private_bus, served, tmp_path):
    out, _, _ = served
    ssl_log = tmp_path / "game.log.gz"
    back = tmp_path / "back.lcmlog"
    to_ssl = subprocess.run(
        [*NAVBENCH, "convert", str(out), "--to", "ssl", str(ssl_log)],
        capture_output=True,
        text=True,
    )
    assert to_ssl.returncode == 0, to_ssl.stderr
    with gzip.open(ssl_log, "rb") as f:
        assert f.read(12) == b"SSL_LOG_FILE"
    to_lcm = subprocess.run(
        [*NAVBENCH, "convert", str(ssl_log), "--to", "lcm", str(back), "--absolute-time"],
        capture_output=True,
        text=True,
    )
    assert to_lcm.returncode == 0, to_lcm.stderr
    before = logs.read_log(out / "run.lcmlog", ["VISION"]).channel("VISION")
    after = logs.read_log(back, ["VISION"]).channel("VISION")
    assert len(after) == len(before) > 100
    for a, b in zip(before, after):
        assert (a.utime, a.capture_utime) == (b.utime, b.capture_utime)
        seen_a = sorted((r.team, r.id, r.x, r.y) for r in a.robots)
        seen_b = sorted((r.team, r.id, r.x, r.y) for r in b.robots)
        assert [k[:2] for k in seen_a] == [k[:2] for k in seen_b]
        # mm in float32: well under a micrometre of a field's metres
        for ra, rb in zip(seen_a, seen_b):
            assert abs(ra[2] - rb[2]) < 1e-6 and abs(ra[3] - rb[3]) < 1e-6
    assert not logs.read_log(back, ["SIM_TRUTH"]).channel("SIM_TRUTH")


def test_the_converted_log_says_it_has_no_truth_and_is_measured_from_vision(
    private_bus, served, tmp_path
):
    out, _, _ = served
    ssl_log = tmp_path / "game.log"
    back = tmp_path / "back.lcmlog"
    subprocess.run(
        [*NAVBENCH, "convert", str(out), "--to", "ssl", str(ssl_log)],
        check=True,
        capture_output=True,
    )
    subprocess.run(
        [*NAVBENCH, "convert", str(ssl_log), "--to", "lcm", str(back)],
        check=True,
        capture_output=True,
    )
    tables = subprocess.run(
        [*NAVBENCH, "tables", str(back), "--out", str(tmp_path / "t")],
        capture_output=True,
        text=True,
    )
    assert tables.returncode == 0, tables.stderr[-2000:]
    assert "no SIM_TRUTH" in tables.stdout
    assert "| blue | 0 |" in tables.stdout  # the robot, its time and speeds from VISION
    referee = subprocess.run(
        [
            str(paths.binary("navbench-referee")),
            "--replay",
            str(back),
            "--input",
            "vision",
            "--tick",
            "vision",
        ],
        capture_output=True,
        text=True,
    )
    assert referee.returncode == 0, referee.stderr
    assert "VISION frames" in referee.stderr
    truth_mode = subprocess.run(
        [str(paths.binary("navbench-referee")), "--replay", str(back)],
        capture_output=True,
        text=True,
    )
    assert truth_mode.returncode == 0
    assert "no SIM_TRUTH in the log" in truth_mode.stderr


def test_a_truncated_ssl_log_gives_what_was_read_and_one_warning(private_bus, served, tmp_path):
    out, _, _ = served
    ssl_log = tmp_path / "game.log"
    subprocess.run(
        [*NAVBENCH, "convert", str(out), "--to", "ssl", str(ssl_log)],
        check=True,
        capture_output=True,
    )
    data = ssl_log.read_bytes()
    cut = tmp_path / "cut.log"
    cut.write_bytes(data[: len(data) // 2 + 7])
    back = tmp_path / "cut.lcmlog"
    done = subprocess.run(
        [*NAVBENCH, "convert", str(cut), "--to", "lcm", str(back)], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    assert done.stderr.count("warning") == 1, done.stderr
    frames = logs.read_log(back, ["VISION"]).channel("VISION")
    assert len(frames) > 10
