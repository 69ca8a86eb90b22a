"""The viewer's server side (issue 16): the log index and its cache, the state at an
instant against the log, path safety, loopback-only binds, clear errors."""

from __future__ import annotations

import http.client
import json
import os
import urllib.error
import urllib.request
from pathlib import Path

import numpy as np
import pytest
from navbench.analysis import logs
from navbench.viewer import index as run_index
from navbench.viewer import scene, server
from viewer_runs import CRASH_UTIME, CRASH_XY, crash_run, serving


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("viewer") / "run"
    crash_run(folder)
    return folder


@pytest.fixture(scope="module")
def index(run_dir):
    return run_index.open_index(run_dir)


def test_index_is_cached_beside_the_run_and_rebuilt_when_the_log_changes(tmp_path):
    folder = tmp_path / "run"
    log = crash_run(folder, tasks=2)
    first = run_index.open_index(folder)
    assert first.cache_dir == folder / run_index.INDEX_DIR
    monkey = pytest.MonkeyPatch()
    monkey.setattr(run_index, "build", lambda log: pytest.fail("read again, not cached"))
    again = run_index.open_index(log)  # from the cache, not read
    monkey.undo()
    assert again.cache_dir == first.cache_dir and again.frames == first.frames
    with open(log, "ab") as f:
        f.write(b"\0")  # a changed log (size) is read again
    rebuilt = run_index.open_index(folder)
    assert rebuilt.meta["key"]["size"] == log.stat().st_size


def test_state_at_is_the_last_truth_frame_at_or_before_t(index, run_dir):
    frames = logs.read_frames(run_dir / "run.lcmlog")
    truth = frames.truth
    times = np.unique(truth["utime"].to_numpy())
    for t in (times[0], times[10] + 1, times[len(times) // 2] - 1, times[-1] + 10**6):
        state = scene.state_at(index, int(t))
        expected_u = times[times <= t].max() if (times <= t).any() else times[0]
        assert state["utime"] == expected_u
        rows = truth[truth["utime"] == expected_u]
        drawn = {(r[0], r[1]): (r[2], r[3]) for r in state["robots"]}
        for r in rows.itertuples():
            x, y = drawn[(r.team, r.id)]
            assert abs(x - r.x) < 1e-5 and abs(y - r.y) < 1e-5


def test_a_task_start_has_its_first_plan(index, run_dir):
    frames = logs.read_frames(run_dir / "run.lcmlog")
    task = index.meta["tasks"][1]
    state = scene.state_at(index, task["first_plan_utime"], (task["team"], task["robot_id"]))
    tel = state["telemetry"]
    assert tel["task_id"] == task["task_id"] and state["task_id"] == task["task_id"]
    row = frames.telemetry[frames.telemetry["task_id"] == task["task_id"]].iloc[0]
    start, count = int(row["sample_start"]), int(row["num_samples"])
    assert len(tel["plan"]) == count
    assert tel["plan"][0][1] == pytest.approx(frames.samples[start][1], abs=1e-6)


def test_the_crash_is_an_event_of_the_run(index):
    crashes = [e for e in index.meta["game_events"] if e["type"] == "BOT_CRASH_UNIQUE"]
    assert [(e["utime"], e["x"], e["y"]) for e in crashes] == [(CRASH_UTIME, *CRASH_XY)]
    assert scene.state_at(index, CRASH_UTIME + 1000)["events"][0]["type"] == "BOT_CRASH_UNIQUE"


def test_dispersion_grid_is_the_task_rasterised(index):
    grid = scene.dispersion_grid(index, index.meta["tasks"][0]["task_id"])
    assert grid["cells"] > 0 and grid["width"] * grid["height"] > 0
    with pytest.raises(KeyError):
        scene.dispersion_grid(index, 9999)


def test_safe_file_refuses_parent_absolute_and_symlinks_out(tmp_path):
    root = tmp_path / "run"
    root.mkdir()
    (root / "ok.txt").write_text("ok")
    (tmp_path / "secret.txt").write_text("secret")
    os.symlink(tmp_path / "secret.txt", root / "out.txt")
    os.symlink(root / "ok.txt", root / "in.txt")
    os.symlink(tmp_path, root / "up")
    assert server.safe_file(root, "ok.txt") == (root / "ok.txt").resolve()
    assert server.safe_file(root, "in.txt") == (root / "ok.txt").resolve()
    for bad in (
        "../secret.txt",
        str(tmp_path / "secret.txt"),
        "out.txt",
        "up/secret.txt",
        "missing.txt",
        "",
        "a/../../secret.txt",
        "ok.txt\0",
    ):
        assert server.safe_file(root, bad) is None, bad


def _raw_get(base: str, path: str):
    """GET `path` exactly as written (no client-side normalisation of ..)."""
    host, port = base.split("//")[1].rstrip("/").split(":")
    conn = http.client.HTTPConnection(host, int(port), timeout=10)
    conn.request("GET", path)
    response = conn.getresponse()
    return response.status, response.read()


def test_server_never_serves_outside_the_run(index, run_dir, tmp_path):
    (run_dir.parent / "secret.txt").write_text("secret")
    link = run_dir / "leak.txt"
    if not link.exists():
        os.symlink(run_dir.parent / "secret.txt", link)
    viewer = server.Viewer(index=index)
    with serving(viewer) as (base, _):
        for path in (
            "/files/../secret.txt",
            "/files/%2e%2e/secret.txt",
            "/files/leak.txt",
            f"/files/{run_dir.parent / 'secret.txt'}",
            "/files//etc/passwd",
            "/static/../../index.py",
            "/static/%2e%2e/index.py",
            "/files/nothing",
        ):
            status, body = _raw_get(base, path)
            assert status == 404 and b"secret" not in body and b"root:" not in body, path
        status, body = _raw_get(base, "/files/view-index/meta.json")
        assert status == 200 and json.loads(body)["key"]
        status, body = _raw_get(base, "/api/state?t=abc")
        assert status == 400 and "t must be" in json.loads(body)["error"]
        status, body = _raw_get(base, "/static/js/main.js")
        assert status == 200 and b"navbenchView" in body


def test_missing_and_corrupt_logs_are_clear_errors(tmp_path):
    with pytest.raises(run_index.ViewerError, match="no such run directory or log"):
        run_index.open_index(tmp_path / "nothing")
    with pytest.raises(run_index.ViewerError, match="no run.lcmlog in this directory"):
        run_index.open_index(tmp_path)
    corrupt = tmp_path / "corrupt.lcmlog"
    corrupt.write_bytes(b"this is not an LCM log at all" * 10)
    with pytest.raises(run_index.ViewerError, match="corrupt.lcmlog"):
        run_index.open_index(corrupt)


def test_bind_is_loopback_unless_host_is_explicit():
    with pytest.raises(server.ViewerError, match="refusing to serve on 0.0.0.0"):
        server.bind("0.0.0.0", 0)
    sock = server.bind("127.0.0.1", 0)
    assert server.url_of(sock).startswith("http://127.0.0.1:")
    sock.close()
    sock = server.bind("0.0.0.0", 0, allow_remote=True)
    sock.close()


def test_cli_refuses_a_remote_bind_without_host(run_dir, capsys):
    from navbench.cli import main

    code = main.main(["view", str(run_dir), "--no-browser", "--port", "0", "--host", "bad host"])
    assert code != 0
    assert "cannot listen on bad host" in capsys.readouterr().err


def test_live_page_gets_only_the_newest_frame():
    from navbench.analysis import synthetic
    from navbench.viewer import live

    state = live.LiveState()
    for k in range(5):
        msg = synthetic.truth_msg(k * 16_667, [(0, 0, 0.1 * k, 0.0, 0.0, 0.0)])
        state.receive("SIM_TRUTH", msg.encode())
    snap = state.snapshot()
    assert snap["version"] == 5 and snap["robots"][0][2] == pytest.approx(0.4)
    assert state.wait_newer(5, 0.01) == 5  # nothing newer: returns at the timeout


def test_view_url_is_loopback(run_dir):
    viewer = server.Viewer(index=run_index.open_index(run_dir))
    with serving(viewer) as (base, _):
        with urllib.request.urlopen(base + "api/run", timeout=10) as response:
            run = json.loads(response.read())
        assert run["mode"] == "log" and len(run["tasks"]) == 4
        with pytest.raises(urllib.error.HTTPError):
            urllib.request.urlopen(base + "api/dispersion?task=77", timeout=10)


def test_tables_carry_a_view_command_per_task(run_dir, tmp_path):
    import pandas as pd
    from navbench.analysis import report

    report.build([run_dir], tmp_path / "tables", progress=False, figures=False)
    tasks = pd.read_csv(tmp_path / "tables" / "tasks.csv")
    assert tasks["view"].tolist() == [
        f"./navbench view {run_dir} --task {t}" for t in tasks["task_id"]
    ]
    markdown = (tmp_path / "tables" / "tasks.md").read_text()
    assert f"`./navbench view {run_dir} --task 3`" in markdown
