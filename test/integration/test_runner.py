"""The experiment runner end to end (issue 6 §7): a tiny scenario run with every process
and navbench-record, Ctrl-C, isolation of parallel runs, the matrix's skip/force,
determinism, replay re-recording and the spy's Java types. Killed and hung processes are
in test_faults.py.

Runs inside the pytest namespace call runner.run_one directly; runner.run_isolated and
the matrix make a fresh namespace per run. Nothing here asserts a wall-clock time.
"""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
import zipfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest
from navbench import paths
from navbench.analysis import logs, messages
from navbench.experiments import bus, matrix, replay, runner, session
from navbench.experiments.manifest import MANIFEST, sha256
from navbench.experiments.spec import PARTICIPANTS, PROCESSES, RunSpec, SpecError
from run_checks import assert_nothing_left

ROOT = paths.repo_root()
TINY = ROOT / "scenarios" / "e2e" / "three_tasks.yaml"  # 3 tasks, about 9 s of sim time
LONG = ROOT / "scenarios" / "thesis" / "simple_scene2.yaml"  # 100 tasks

# Every channel a run of TINY must leave in its log. GAME_EVENT is only sent on a foul.
CHANNELS = {
    "VISION",
    "SIM_TRUTH",
    "COMMANDS_BLUE",
    "COMMANDS_YELLOW",
    "SIM_CONTROL",
    "NAV_TASK",
    "NAV_TELEMETRY",
    "REFEREE",
    "REFEREE_COMMAND",
    "TASK_EVENT",
    "SYNC",
    "PROCESS_STATUS",
}
# Every key the issue lists for manifest.json, under the names the runner uses.
MANIFEST_KEYS = {
    "scenario_file",
    "scenario_sha256",
    "strategy",
    "strategy_params",
    "strategy_defaults",
    "seed",
    "scenario_seed",
    "realism",
    "git_revision",
    "tools",
    "node_versions",
    "started",
    "ended",
    "sim_time_s",
    "wall_time_s",
    "exit_codes",
    "processes",
    "status",
    "reason",
}


def spec(
    tmp_path: Path,
    name: str,
    scenario: Path = TINY,
    strategy: str = "tbbes",
    seed: int = 1,
    **kwargs,
) -> RunSpec:
    return RunSpec(
        scenario=scenario, strategy=strategy, seed=seed, out_dir=tmp_path / name, **kwargs
    )


def truth_payloads(log_path: Path):
    return [data for channel, _t, data in logs.iter_events(log_path) if channel == "SIM_TRUTH"]


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    """One run of TINY with realistic vision (seeded noise), shared by several tests."""
    if not bus.in_private_namespace():
        pytest.fail("run with: python -m navbench bus run -- python -m pytest ...")
    bus.configure_loopback()
    out = tmp_path_factory.mktemp("tiny")
    result = runner.run_one(spec(out, "run", realism="realistic"), quiet=True)
    assert result.ok, result.reason
    return result


def test_tiny_run_leaves_a_complete_log_manifest_and_stderr_logs(private_bus, tiny_run):
    out = tiny_run.spec.out_dir
    manifest = json.loads((out / MANIFEST).read_text())
    assert manifest == tiny_run.manifest
    assert MANIFEST_KEYS <= set(manifest)
    assert manifest["status"] == "ok" and manifest["reason"] == ""
    assert manifest["scenario_file"] == str(TINY)
    assert manifest["scenario_sha256"] == sha256(TINY)
    assert (manifest["strategy"], manifest["seed"], manifest["scenario_seed"]) == ("tbbes", 1, 3001)
    assert manifest["realism"] == "realistic"
    assert manifest["limits"] == {"vmax": 3.0, "amax": 3.0, "brake": 3.0}
    assert "random_samples:" in manifest["strategy_defaults"]
    assert manifest["tools"]["lcm"] == "1.5.3"
    # every node announced its version in PROCESS_STATUS
    assert {"sim", *PARTICIPANTS} <= set(manifest["node_versions"])
    assert manifest["sim_time_s"] > 3.0 and manifest["wall_time_s"] > 0
    assert manifest["frames"] == pytest.approx(manifest["sim_time_s"] * 60, abs=2)
    assert manifest["missing_truth_frames"] == 0
    # every process exits 0 (the recorder when the runner stops it, the others by themselves)
    assert manifest["exit_codes"] == {n: 0 for n in PROCESSES}
    # the recording holds every message of every process of the run, and says so by sender
    recording = manifest["recording"]
    assert set(recording["own"]) == set(PROCESSES)
    assert recording["own_lost"] == 0 and recording["problems"] == []
    assert recording["foreign"] == {"senders": 0, "messages": 0, "lost": 0}
    assert recording["messages"] == sum(manifest["channels"].values())
    assert (out / "recording.json").is_file()
    # The run's bus is split (docs/lockstep.md, "The uplink"): what only the simulator reads
    # came from the processes' uplink senders, nothing else did, and the log has all of it.
    uplink = {"SYNC", "COMMANDS_BLUE", "COMMANDS_YELLOW", "SIM_CONTROL"}
    senders = json.loads((out / "recording.json").read_text())["senders"]
    for sender in senders:
        channels = set(sender["channels"]) - {"PROCESS_STATUS", "LCM_SELF_TEST"}
        assert channels <= uplink or not channels & uplink, sender
    on_uplink = {s["participant"] for s in senders if set(s["channels"]) & uplink}
    assert on_uplink == {*PARTICIPANTS, session.RECORDER}, on_uplink
    for name in PROCESSES:
        assert (out / f"{name}.stderr").is_file(), name
        assert manifest["processes"][name]["stderr"] == f"{name}.stderr"
    assert_nothing_left(manifest)

    log = logs.read_log(out / session.LOG_NAME)
    assert CHANNELS <= set(log.messages), CHANNELS - set(log.messages)
    assert log.problems == []
    frames = [m.frame_number for m in log.channel("SIM_TRUTH")]
    assert frames == list(range(manifest["frames"]))
    assert manifest["channels"]["SIM_TRUTH"] == manifest["frames"]
    done = messages.nbmsg.task_event_t.EVENT_SCENARIO_DONE
    events = [m.event for m in log.channel("TASK_EVENT")]
    assert events[-1] == done and events.count(done) == 1
    assert events.count(messages.nbmsg.task_event_t.EVENT_START) == 3
    syncs = {m.participant for m in log.channel("SYNC")}
    assert syncs == {*PARTICIPANTS, "recorder"}
    # every participant's SYNC of every frame: the lockstep, and its record, are whole
    assert len(log.channel("SYNC")) == len(syncs) * manifest["frames"]


def test_same_scenario_and_seed_give_identical_sim_truth(private_bus, tiny_run, tmp_path):
    again = runner.run_one(spec(tmp_path, "again", realism="realistic"), quiet=True)
    assert again.ok, again.reason
    first = truth_payloads(tiny_run.spec.out_dir / session.LOG_NAME)
    second = truth_payloads(again.spec.out_dir / session.LOG_NAME)
    assert len(first) == tiny_run.manifest["frames"] > 200
    assert second == first


def test_parallel_isolated_runs_do_not_hear_each_other(private_bus, tmp_path):
    specs = [spec(tmp_path, f"seed{seed}", seed=seed, realism="realistic") for seed in (1, 2)]
    with ThreadPoolExecutor(2) as pool:
        results = list(pool.map(runner.run_isolated, specs))
    for result in results:
        assert result.ok, result.reason
        log = logs.read_log(result.spec.out_dir / session.LOG_NAME)
        own = {p["pid"] for p in result.manifest["processes"].values()}
        statuses = log.channel("PROCESS_STATUS")
        assert statuses and {m.pid for m in statuses} <= own
        assert {m.participant for m in log.channel("SYNC")} == {*PARTICIPANTS, "recorder"}
        # One simulator per bus, and a whole record: every frame once, in order, and no
        # sender the run does not know.
        frames = [m.frame_number for m in log.channel("SIM_TRUTH")]
        assert frames == list(range(result.manifest["frames"]))
        assert result.manifest["recording"]["foreign"]["senders"] == 0
    first, second = (truth_payloads(r.spec.out_dir / session.LOG_NAME) for r in results)
    assert first != second  # different seeds, different noise and sampling


def test_matrix_skips_finished_runs_and_reruns_them_with_force(private_bus, tmp_path):
    specs = matrix.specs([TINY], ["vg", "tbb"], [1], tmp_path / "m")
    first = matrix.run_matrix(specs, jobs=2, quiet=True)
    assert [(r.ok, r.skipped) for r in first.results] == [(True, False)] * 2, [
        r.reason for r in first.results
    ]
    stamps = [(s.out_dir / MANIFEST).stat().st_mtime_ns for s in specs]
    again = matrix.run_matrix(specs, jobs=2, quiet=True)
    assert [(r.ok, r.skipped) for r in again.results] == [(True, True)] * 2
    assert [(s.out_dir / MANIFEST).stat().st_mtime_ns for s in specs] == stamps
    forced = matrix.run_matrix(specs[:1], jobs=1, force=True, quiet=True)
    assert [(r.ok, r.skipped) for r in forced.results] == [(True, False)]
    assert (specs[0].out_dir / MANIFEST).stat().st_mtime_ns != stamps[0]
    assert (specs[1].out_dir / MANIFEST).stat().st_mtime_ns == stamps[1]


def test_matrix_rejects_bad_input_before_any_run(private_bus, tmp_path):
    bad = matrix.specs([TINY, tmp_path / "nope.yaml"], ["vg"], [1], tmp_path / "m")
    with pytest.raises(SpecError, match="nope.yaml does not exist"):
        matrix.run_matrix(bad, jobs=1, quiet=True)
    assert not (tmp_path / "m").exists()


@pytest.mark.parametrize(
    "case", ["missing scenario", "unknown strategy", "unwritable", "bad fault"]
)
def test_bad_input_is_a_clear_error_before_any_process(private_bus, tmp_path, case):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a directory")
    specs = {
        "missing scenario": (
            spec(tmp_path, "out", scenario=tmp_path / "missing.yaml"),
            r"scenario file .*missing\.yaml does not exist",
        ),
        "unknown strategy": (
            spec(tmp_path, "out", strategy="warp-drive"),
            r"unknown strategy 'warp-drive' \(known: .*tbbes",
        ),
        "unwritable": (
            RunSpec(TINY, "vg", 1, blocker / "out"),
            r"output directory .*a-file/out cannot be written: Not a directory",
        ),
        "bad fault": (
            spec(tmp_path, "out", fault="explode:sim@3"),
            r"fault 'explode:sim@3' is not ACTION:PROCESS@FRAME",
        ),
    }
    run_spec, message = specs[case]
    with pytest.raises(SpecError, match=message):
        runner.run_one(run_spec, quiet=True)
    assert list(tmp_path.rglob("*.stderr")) == []
    assert list(tmp_path.rglob(session.LOG_NAME)) == []


def test_a_finished_run_is_not_rerun_without_force(private_bus, tiny_run, tmp_path):
    before = (tiny_run.spec.out_dir / MANIFEST).read_text()
    with pytest.raises(SpecError, match="holds a finished run; pass --force"):
        runner.run_one(tiny_run.spec, quiet=True)
    skipped = runner.run_isolated(tiny_run.spec)
    assert skipped.ok and skipped.skipped
    assert (tiny_run.spec.out_dir / MANIFEST).read_text() == before


def test_cli_bad_input_is_one_line_without_a_traceback(private_bus, tmp_path):
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "navbench",
            "run",
            "--scenario",
            str(tmp_path / "missing.yaml"),
            "--strategy",
            "tbbes",
            "--out",
            str(tmp_path / "x"),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 1
    assert done.stderr.strip().splitlines() == [
        f"navbench: error: scenario file {tmp_path / 'missing.yaml'} does not exist"
    ]


CHILD = """
import sys
from pathlib import Path
from navbench.experiments import runner
from navbench.experiments.spec import RunSpec
spec = RunSpec(Path(sys.argv[1]), "tbbes", 1, Path(sys.argv[2]))
result = runner.run_one(spec, quiet=True)
sys.exit(0 if result.ok else 3)
"""


def test_ctrl_c_stops_every_process_and_writes_the_manifest(private_bus, tmp_path):
    out = tmp_path / "interrupted"
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, str(LONG), str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        # the 100-task scenario runs for minutes: wait until the simulator is stepping
        limit = time.monotonic() + 60
        while (
            not (out / session.LOG_NAME).exists()
            or (out / session.LOG_NAME).stat().st_size < 200_000
        ):
            assert child.poll() is None, child.communicate()
            assert time.monotonic() < limit, "the run did not start"
            time.sleep(0.1)
        child.send_signal(signal.SIGINT)
        _, err = child.communicate(timeout=60)
    finally:
        if child.poll() is None:
            child.kill()
    assert child.returncode == 3, err
    manifest = json.loads((out / MANIFEST).read_text())
    assert manifest["status"] == "failed"
    assert manifest["interrupted"] is True
    assert manifest["reason"] == "interrupted by SIGINT (Ctrl-C)"
    assert_nothing_left(manifest)
    log = logs.read_log(out / session.LOG_NAME, ["SIM_TRUTH"])
    frames = [m.frame_number for m in log.channel("SIM_TRUTH")]
    assert log.problems == [] and len(frames) > 30
    assert frames == list(range(len(frames)))


def test_replay_rerecords_a_real_run_log(private_bus, tiny_run, tmp_path, monkeypatch):
    monkeypatch.setenv("LCM_DEFAULT_URL", private_bus)
    original = tiny_run.spec.out_dir / session.LOG_NAME
    recorded = tmp_path / "replayed.lcmlog"
    # at eight times the recording's own pace: the recorder keeps up and says it did
    result = replay.replay(original, speed=8, record=recorded)
    assert result.record == recorded
    assert result.missing == {}, result.missing
    assert (result.lost, result.kernel_drops) == (0, 0)
    assert set(result.played) >= CHANNELS
    # what analysis uses is keyed by sim time inside each message: identical payloads
    assert truth_payloads(recorded) == truth_payloads(original)
    assert list(tmp_path.glob("*.stderr")) == []  # the tools' stderr is not left around
    with pytest.raises(ValueError, match="would overwrite"):
        replay.replay(original, record=original)


def test_spy_types_jar_holds_every_nbmsg_type(tmp_path, monkeypatch):
    if any(replay.shutil.which(t) is None for t in ("javac", "jar", "java")):
        pytest.skip("no JDK here")
    monkeypatch.setenv("NAVBENCH_BUILD_DIR", str(tmp_path))  # a fresh build, not the cache
    jar = replay.java_types_jar()
    assert jar == tmp_path / "java" / "nbmsg.jar"
    names = set(zipfile.ZipFile(jar).namelist())
    types = sorted(p.stem for p in (ROOT / "lcmtypes").glob("*.lcm"))
    assert types and {f"nbmsg/{t}.class" for t in types} <= names
    # the classes load against lcm.jar: javap resolves one through the class path
    done = subprocess.run(
        ["javap", "-cp", f"{jar}:{replay._lcm_jar()}", "nbmsg.sim_truth_t"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert "implements lcm.lcm.LCMEncodable" in done.stdout
    stamp = jar.stat().st_mtime_ns
    assert replay.java_types_jar() == jar and jar.stat().st_mtime_ns == stamp  # cached
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(replay.ToolMissing, match="no display"):
        replay.spy()


def test_spy_without_a_jdk_says_what_is_missing(monkeypatch):
    monkeypatch.setattr(replay.shutil, "which", lambda tool: None)
    with pytest.raises(replay.ToolMissing, match="needs a JDK .*default-jdk-headless"):
        replay.java_types_jar()
