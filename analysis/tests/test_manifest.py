"""The run's record (experiments/manifest.py): finished or not, atomic writes, and the
reason a run failed, from a stand-in outcome."""

from __future__ import annotations

import json
from pathlib import Path
from types import SimpleNamespace

from navbench.experiments import manifest, processes, session
from navbench.experiments.blame import RunFailure


def test_a_directory_is_finished_only_when_its_manifest_says_ok(tmp_path):
    assert not manifest.finished(tmp_path)
    manifest.write(tmp_path, {"status": "running"})
    assert not manifest.finished(tmp_path)
    manifest.write(tmp_path, {"status": "ok"})
    assert manifest.finished(tmp_path)
    assert not (tmp_path / "manifest.json.tmp").exists()
    (tmp_path / manifest.MANIFEST).write_text("{half")
    assert not manifest.finished(tmp_path)


def test_sha256_of_a_file(tmp_path):
    (tmp_path / "a").write_bytes(b"abc")
    assert (
        manifest.sha256(tmp_path / "a")
        == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    )


def _prepared(out: Path):
    return SimpleNamespace(
        out=out,
        log_path=out / session.LOG_NAME,
        summary_path=out / "sim_summary.json",
        recording_path=out / session.RECORDING_NAME,
        spec=SimpleNamespace(key=lambda: "s/vg/seed1"),
    )


def _outcome(tmp_path, **kw):
    return manifest.Outcome(processes.ProcessGroup(tmp_path / "procs"), **kw)


def test_a_missing_log_is_on_record_as_a_log_problem(tmp_path):
    went = manifest.how_it_went(_prepared(tmp_path), _outcome(tmp_path))
    # no log, no recorder summary: no SIM_TRUTH frame is missing (none was published), but
    # the log's absence is a problem on record
    assert went["log_problems"] == [f"{tmp_path / session.LOG_NAME}: no log"]
    assert went["status"] == "ok" and went["missing_truth_frames"] == 0


def test_the_reason_of_a_failure_an_interruption_and_leftovers(tmp_path):
    failure = RunFailure(
        "referee exited with status 1: bad", "referee", "bad", "exited with status 1", "referee"
    )
    went = manifest.how_it_went(_prepared(tmp_path), _outcome(tmp_path, failure=failure))
    assert (went["status"], went["reason"], went["failed_process"], went["detected_by"]) == (
        "failed",
        "referee exited with status 1: bad",
        "referee",
        "referee",
    )
    went = manifest.how_it_went(
        _prepared(tmp_path), _outcome(tmp_path, interrupted="interrupted by SIGTERM")
    )
    assert (went["reason"], went["interrupted"]) == ("interrupted by SIGTERM", True)
    went = manifest.how_it_went(_prepared(tmp_path), _outcome(tmp_path, leftovers=[4711]))
    assert went["reason"] == "processes left after the run: [4711]"


def test_missing_frames_fail_an_otherwise_clean_run(tmp_path):
    (tmp_path / "sim_summary.json").write_text(json.dumps({"frames": 3, "sim_time_s": 0.05}))
    went = manifest.how_it_went(_prepared(tmp_path), _outcome(tmp_path))
    assert went["status"] == "failed"
    assert went["reason"] == (
        "the recording lacks messages of the run's own processes: "
        "3 SIM_TRUTH frame(s), first [0, 1, 2]"
    )


def test_conclude_writes_the_final_manifest(tmp_path):
    record = {"status": "running", "reason": ""}
    out = manifest.conclude(_prepared(tmp_path), record, _outcome(tmp_path))
    assert json.loads((tmp_path / manifest.MANIFEST).read_text()) == out
    assert out["status"] == "ok" and "ended" in out
