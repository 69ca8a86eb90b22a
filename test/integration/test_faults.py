"""Fault injection (issue 8 §2): every process of a run (the simulator, both planners, the
referee, the coach and the recorder) is killed with SIGKILL mid-run, and separately
stopped with SIGSTOP so that it hangs. Each time the run must end as failed, with a reason
naming the process and what happened to it; no process may be left; the log must be
readable up to the fault; the manifest must say who failed, how, and who noticed. Then a
matrix with one injected failure must complete the other runs and report the failed one.

The faults go through RunSpec.fault ("kill:PROCESS@FRAME", "stop:PROCESS@FRAME"), which
the runner applies once it sees SIM_TRUTH frame FRAME on the bus. Who detects what:

- a killed process is seen dying by the runner (its own exit status names it);
- a stopped participant (the recorder is one) misses its lockstep deadline, which the
  simulator reports;
- a stopped simulator is caught by the runner's watchdog (the log stops growing).

"Fails within its deadline" is checked as: the run ended (well before RunSpec.timeout_s)
with that reason. Nothing here asserts a wall-clock time.
"""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from navbench import paths
from navbench.analysis import logs, messages
from navbench.experiments import blame, runner, session
from navbench.experiments.manifest import MANIFEST
from navbench.experiments.spec import PARTICIPANTS, RunSpec
from run_checks import alive, assert_nothing_left

ROOT = paths.repo_root()
TINY = ROOT / "scenarios" / "e2e" / "three_tasks.yaml"  # 3 tasks, a few seconds of sim time
FAULT_FRAME = 90  # 1.5 s of sim time: every process is busy by then
STOP_DEADLINE_MS = 400  # short, so that the hung cases end quickly
KILL_DEADLINE_MS = 1000
# Far beyond any case here: a fault that is not detected fails on this, not by hanging.
TIMEOUT_S = 120.0

CASES = [
    (name, action)
    for action in ("kill", "stop")
    for name in ("sim", "planner-blue", "planner-yellow", "referee", "coach", "recorder")
]
# every process the simulator waits for each frame
PARTICIPANTS = {*PARTICIPANTS, "recorder"}


def expected_failure(process: str, action: str):
    """(start of the reason's first line, manifest failure_cause, manifest detected_by)."""
    if action == "kill":
        return (f"{process} was killed by signal SIGKILL", "killed by signal SIGKILL", process)
    if process in PARTICIPANTS:
        return (
            f"{process} missed its lockstep deadline ({STOP_DEADLINE_MS} ms, frame ",
            "missed its lockstep deadline",
            "sim",
        )
    return ("sim hung: no progress", "hung: no progress", "runner")


def truth_frames(log_path: Path):
    log = logs.read_log(log_path, ["SIM_TRUTH"])
    return log, [m.frame_number for m in log.channel("SIM_TRUTH")]


@pytest.mark.parametrize("process,action", CASES, ids=[f"{a}-{p}" for p, a in CASES])
def test_a_killed_or_hung_process_fails_the_run_naming_it(private_bus, tmp_path, process, action):
    fault = f"{action}:{process}@{FAULT_FRAME}"
    out = tmp_path / "run"
    deadline_ms = STOP_DEADLINE_MS if action == "stop" else KILL_DEADLINE_MS
    spec = RunSpec(
        scenario=TINY,
        strategy="tbbes",
        seed=1,
        out_dir=out,
        fault=fault,
        deadline_ms=deadline_ms,
        timeout_s=TIMEOUT_S,
    )
    result = runner.run_one(spec, quiet=True)

    # the run failed, and the first line of the reason says who and why
    assert not result.ok
    first_line, cause, detected_by = expected_failure(process, action)
    assert result.reason.splitlines()[0].startswith(first_line), result.reason
    if action == "stop" and process != "sim":
        # the simulator caught it: its own verdict follows, naming the process as it knows it
        said = result.reason.splitlines()[0].split("; ", 1)[1]
        assert said.startswith(
            f"sim exited with status {blame.SIM_DEADLINE_MISSED}: "
        ), result.reason
        assert process in said
        # the runner says the process was stopped, not merely slow
        assert "(it is stopped: process state T)" in result.reason.splitlines()[0]
    if action == "stop" and process == "sim":
        assert "(it is stopped: process state T)" in result.reason.splitlines()[0]
        assert "the log did not grow for" in result.reason.splitlines()[0]

    # the manifest on disk says what happened
    manifest = json.loads((out / MANIFEST).read_text())
    assert manifest == result.manifest
    assert manifest["status"] == "failed" and manifest["interrupted"] is False
    assert manifest["reason"] == result.reason
    assert (manifest["failed_process"], manifest["failure_cause"], manifest["detected_by"]) == (
        process,
        cause,
        detected_by,
    )
    assert manifest["fault"] == fault
    assert manifest["fault_applied_at_frame"] >= FAULT_FRAME
    assert isinstance(manifest["stderr_tail"], str)
    if detected_by == "sim" and process != "sim":  # its verdict, with the victim's stderr
        assert "navbench-sim: run failed: " in manifest["stderr_tail"]
    if action == "kill":
        assert manifest["exit_codes"][process] == -signal.SIGKILL
    else:
        # continued before the shutdown's SIGINT, it left by itself instead of being
        # SIGKILLed at the end of the grace period
        assert manifest["exit_codes"][process] >= 0, manifest["exit_codes"]
    assert_nothing_left(manifest)

    # the log is readable up to the fault
    log, frames = truth_frames(out / session.LOG_NAME)
    assert frames == list(range(len(frames)))
    if process == "recorder" and action == "kill":
        # The victim wrote the log: what it had not flushed (at most 50 ms) is lost, and a
        # SIGKILL may cut its last event: read_log warns and stops there.
        assert frames
        assert all(
            "trailing bytes" in p or "corrupt event" in p for p in log.problems
        ), log.problems
    elif process == "recorder":
        # Continued before the SIGINT, it closed the log properly; the simulator waited
        # for it, so every frame up to the fault is there.
        assert log.problems == []
        assert len(frames) >= manifest["fault_applied_at_frame"]
    else:
        assert log.problems == []
        assert len(frames) > manifest["fault_applied_at_frame"]


def test_a_matrix_with_one_injected_failure_completes_the_others_and_reports_it(
    private_bus, tmp_path
):
    out = tmp_path / "matrix"
    victim = "three_tasks/tbb/seed1"
    fault = f"kill:planner-blue@{FAULT_FRAME}"
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "navbench",
            "matrix",
            "--scenarios",
            str(TINY),
            "--strategies",
            "vg,tbb",
            "--seeds",
            "1,2",
            "--jobs",
            "2",
            "--out",
            str(out),
            "--no-tables",
            "--quiet",
            "--fault",
            f"{victim}={fault}",
        ],
        capture_output=True,
        text=True,
        check=False,
        timeout=600,
    )
    # the exit status says that a run failed, the summary says which and why
    assert done.returncode == 3, done.stderr
    lines = done.stderr.splitlines()
    assert any(
        line.startswith("navbench matrix: 3 ok (0 already finished, skipped), 1 failed")
        for line in lines
    ), done.stderr
    failed = [line.strip() for line in lines if line.strip().startswith("FAILED")]
    assert len(failed) == 1, done.stderr
    assert failed[0].startswith(f"FAILED {victim}: planner-blue was killed by signal SIGKILL")
    assert failed[0].endswith(f"({out / 'three_tasks' / 'tbb' / 'seed1'})")

    scenario_done = messages.nbmsg.task_event_t.EVENT_SCENARIO_DONE
    for strategy in ("vg", "tbb"):
        for seed in (1, 2):
            run_dir = out / "three_tasks" / strategy / f"seed{seed}"
            manifest = json.loads((run_dir / MANIFEST).read_text())
            assert_nothing_left(manifest)
            key = f"three_tasks/{strategy}/seed{seed}"
            if key == victim:
                assert manifest["status"] == "failed"
                assert (manifest["failed_process"], manifest["fault"]) == ("planner-blue", fault)
                continue
            # every other run is complete: manifest ok, whole log, the scenario finished
            assert manifest["status"] == "ok", (key, manifest["reason"])
            assert manifest["fault"] is None
            log = logs.read_log(run_dir / session.LOG_NAME, ["SIM_TRUTH", "TASK_EVENT"])
            assert log.problems == []
            frames = [m.frame_number for m in log.channel("SIM_TRUTH")]
            # every frame once, in order, and nothing of the run's own processes lost
            assert frames == list(range(manifest["frames"])), key
            assert manifest["recording"]["own_lost"] == 0, key
            assert [m.event for m in log.channel("TASK_EVENT")][-1] == scenario_done


def test_a_matrix_fault_for_an_unknown_run_is_a_clear_error(private_bus, tmp_path):
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "navbench",
            "matrix",
            "--scenarios",
            str(TINY),
            "--strategies",
            "vg",
            "--seeds",
            "1",
            "--out",
            str(tmp_path / "m"),
            "--no-tables",
            "--quiet",
            "--fault",
            "three_tasks/vg/seed9=kill:sim@3",
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 1
    assert done.stderr.strip().splitlines()[-1] == (
        "navbench: error: --fault 'three_tasks/vg/seed9=kill:sim@3': not KEY=FAULT with KEY "
        "one of the runs (three_tasks/vg/seed1)"
    )
    assert not (tmp_path / "m").exists()


def test_a_killed_runner_leaves_no_process_and_no_running_manifest(private_bus, tmp_path):
    """The runner itself is SIGKILLed mid-run (kill:runner@FRAME): its processes get SIGTERM
    from the kernel and stop, and run_isolated, its parent, turns the manifest it left at
    "running" into a failed one that says so."""
    out = tmp_path / "run"
    spec = RunSpec(
        scenario=TINY,
        strategy="tbbes",
        seed=1,
        out_dir=out,
        fault=f"kill:runner@{FAULT_FRAME}",
        timeout_s=TIMEOUT_S,
    )
    result = runner.run_isolated(spec)
    assert not result.ok
    assert result.reason.startswith(
        "the runner exited with status -9 before it finished " "the manifest"
    ), result.reason
    manifest = json.loads((out / MANIFEST).read_text())
    assert manifest["status"] == "failed" and manifest["reason"] == result.reason
    # Every process of the run named the run's directory on its command line.
    deadline = time.monotonic() + 15
    while (left := _processes_naming(out)) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert left == [], left
    # what the recorder had when its SIGTERM came is a readable log
    _log, frames = truth_frames(out / session.LOG_NAME)
    assert frames == list(range(len(frames))) and len(frames) >= FAULT_FRAME


def _processes_naming(path: Path):
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            argv = (entry / "cmdline").read_bytes()
        except OSError:
            continue
        if str(path).encode() in argv and alive(int(entry.name)):
            found.append(argv.replace(b"\0", b" ").decode(errors="replace"))
    return found
