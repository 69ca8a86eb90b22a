"""The viewer's live mode on a real private bus (issue 16 §2, §5): a page fed over the
WebSocket shows frames arriving from a lockstep run, and ``navbench run --view`` serves
the run live from inside its namespace on the socket it made before entering it."""

from __future__ import annotations

import asyncio
import json
import subprocess
import sys
import threading
from pathlib import Path

from navbench import paths
from navbench.experiments import runner
from navbench.experiments.spec import RunSpec
from navbench.viewer import live, server

ROOT = paths.repo_root()
TINY = ROOT / "scenarios" / "e2e" / "three_tasks.yaml"
ARTIFACTS = paths.build_dir() / "test-artifacts" / "viewer"
sys.path.insert(0, str(ROOT / "analysis" / "tests"))
from test_viewer_browser import browser  # noqa: E402,F401 - the chromium fixture
from viewer_runs import serving  # noqa: E402


def test_live_page_shows_frames_arriving_from_a_lockstep_run(private_bus, browser, tmp_path):  # noqa: F811
    state = live.LiveState()
    listener = live.Listener(state).start()
    try:
        viewer = server.Viewer(live=state, division="B")
        with serving(viewer) as (base, _):
            page = browser.new_page(viewport={"width": 1400, "height": 850})
            page.goto(base)
            page.wait_for_function("window.navbenchView && window.navbenchView.mode === 'live'")
            spec = RunSpec(scenario=TINY, strategy="vg", seed=1, out_dir=tmp_path / "run")
            done = {}
            thread = threading.Thread(
                target=lambda: done.update(result=runner.run_one(spec, quiet=True))
            )
            thread.start()
            page.wait_for_function("window.navbenchView.clock().framesDrawn >= 30", timeout=120_000)
            first = page.evaluate("() => window.navbenchView.drawn()")
            page.wait_for_function(
                f"window.navbenchView.drawn().utime > {first['utime']}", timeout=60_000
            )
            later = page.evaluate("() => window.navbenchView.drawn()")
            ARTIFACTS.mkdir(parents=True, exist_ok=True)
            page.screenshot(path=str(ARTIFACTS / "live.png"))
            thread.join(timeout=300)
            page.close()
        assert done["result"].ok, done["result"].reason
    finally:
        listener.stop()
    assert first["robots"] and later["utime"] > first["utime"]
    # a slow page is sent the newest frame, not every one: it never asks for more than it drew
    assert state.version >= later["frame"] - first["frame"]
    assert state.received["SIM_TRUTH"] == state.version

    _shoot_the_recorded_run(browser, spec.out_dir)


def _shoot_the_recorded_run(browser, run_dir: Path) -> None:  # noqa: F811
    """The recorded run in log mode at task 1's first plan: the screenshot of
    docs/viewer.md (build/test-artifacts/viewer/recorded-run.png)."""
    from navbench.viewer import index as run_index

    viewer = server.Viewer(index=run_index.open_index(run_dir))
    with serving(viewer) as (base, _):
        page = browser.new_page(viewport={"width": 1400, "height": 850})
        page.goto(base)
        page.wait_for_function("window.navbenchView && window.navbenchView.ready")
        run = page.evaluate("() => window.navbenchView.run()")
        task = run["tasks"][min(1, len(run["tasks"]) - 1)]
        drawn = page.evaluate(
            "async (id) => { await window.navbenchView.selectTask(id); "
            "await window.navbenchView.setDispersion(true); return window.navbenchView.drawn(); }",
            task["task_id"],
        )
        assert drawn["plan"]["task_id"] == task["task_id"] and drawn["plan"]["samples"] > 1
        page.screenshot(path=str(ARTIFACTS / "recorded-run.png"))
        page.close()


async def _watch(url: str, frames_wanted: int):
    import aiohttp

    seen, ended = [], None
    async with aiohttp.ClientSession() as session:
        async with session.ws_connect(url.replace("http", "ws") + "api/live") as ws:
            await ws.send_str(json.dumps({"type": "ready"}))
            async for message in ws:
                body = json.loads(message.data)
                if body["type"] == "ended":
                    ended = body
                    break
                seen.append(body)
                await ws.send_str(json.dumps({"type": "ready"}))
    return seen, ended


def test_run_view_serves_the_run_live_from_its_namespace(private_bus, tmp_path):
    out = tmp_path / "run"
    command = [
        sys.executable,
        "-m",
        "navbench",
        "run",
        "--scenario",
        str(TINY),
        "--strategy",
        "vg",
        "--out",
        str(out),
        "--view",
        "--no-browser",
        "--port",
        "0",
    ]
    process = subprocess.Popen(command, stderr=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        url = None
        for line in process.stderr:
            if "navbench run --view: the run live at " in line:
                url = line.split(" at ")[1].strip()
                break
        assert url and url.startswith("http://127.0.0.1:"), url
        seen, ended = asyncio.run(asyncio.wait_for(_watch(url, 10), timeout=300))
        rest = process.stderr.read()
        assert process.wait(timeout=60) == 0, rest
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    assert len(seen) >= 10 and all(s["robots"] for s in seen)
    utimes = [s["utime"] for s in seen]
    assert utimes == sorted(utimes) and utimes[-1] > utimes[0]
    assert ended and ended["view_command"] == f"./navbench view {out}"
    assert (Path(out) / "run.lcmlog").is_file()
    assert f"./navbench view {out}" in rest
