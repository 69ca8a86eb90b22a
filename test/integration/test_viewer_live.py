"""The viewer's live mode on a real private bus (issue 16 §2, §5): a page fed over the
WebSocket shows frames arriving from a lockstep run, and ``navbench run --view`` serves
the run live from inside its namespace on the socket it made before entering it."""

from __future__ import annotations

import asyncio
import json
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from navbench import paths
from navbench.experiments import bus, runner
from navbench.experiments.spec import RunSpec
from navbench.viewer import live, server

ROOT = paths.repo_root()
TINY = ROOT / "scenarios" / "e2e" / "three_tasks.yaml"
ARTIFACTS = paths.build_dir() / "test-artifacts" / "viewer"
sys.path.insert(0, str(ROOT / "analysis" / "tests"))
from test_viewer_browser import launched_chromium  # noqa: E402
from viewer_runs import serving  # noqa: E402


@pytest.fixture
def browser(quiet_namespace):
    """Chromium for one test: started after the namespace was found quiet and closed
    before it is checked again (its processes hold no LCM socket, but they are residents)."""
    with launched_chromium() as chromium:
        yield chromium


PACER = "viewer-pacer"
FRAME_S = 1 / 60


def _pace_real_time(stop: threading.Event, paced: dict) -> None:
    """A lockstep participant that holds each frame until its sim time has passed on the
    wall clock: the run goes at 60 frames/s of sim in real time, as on a real field."""
    import lcm
    from navbench.analysis import messages, wire

    nb = messages.nbmsg
    lc = lcm.LCM()
    out = bus.Publisher(lc, bus.RUN_UPLINK_URL)  # the runner splits the run's bus
    frames: list = []
    lc.subscribe("SIM_TRUTH", lambda _c, data: frames.append(wire.decode_truth(data)[:2]))
    origin, last_ready = None, 0.0
    while not stop.is_set():
        if origin is None and not frames and time.monotonic() - last_ready > 0.1:
            ready = nb.process_status_t()
            ready.participant, ready.state, ready.detail = PACER, ready.STATE_READY, "pacer"
            out.publish("PROCESS_STATUS", ready.encode())
            last_ready = time.monotonic()
        lc.handle_timeout(5)
        while frames:
            utime, frame = frames.pop(0)
            if origin is None:
                origin = time.monotonic() - utime / 1e6
            time.sleep(max(0.0, origin + utime / 1e6 - time.monotonic()))
            sync = nb.sync_t()
            sync.utime, sync.frame_number, sync.participant = utime, frame, PACER
            out.publish("SYNC", sync.encode())
            paced["frames"] = paced.get("frames", 0) + 1
            paced["wall_s"] = time.monotonic() - origin  # first to last frame


def test_live_page_shows_frames_arriving_from_a_lockstep_run(private_bus, browser, tmp_path):
    state = live.LiveState()
    listener = live.Listener(state).start()
    stop, paced = threading.Event(), {}
    pacer = threading.Thread(target=_pace_real_time, args=(stop, paced))
    try:
        viewer = server.Viewer(live=state, division="B")
        with serving(viewer) as (base, _):
            page = browser.new_page(viewport={"width": 1400, "height": 850})
            page.goto(base)
            page.wait_for_function("window.navbenchView && window.navbenchView.mode === 'live'")
            spec = RunSpec(
                scenario=TINY,
                strategy="vg",
                seed=1,
                out_dir=tmp_path / "run",
                extra_participants=(PACER,),
            )
            done = {}
            thread = threading.Thread(
                target=lambda: done.update(result=runner.run_one(spec, quiet=True))
            )
            pacer.start()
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
            clock = page.evaluate("() => window.navbenchView.clock()")
            lag = state.version - 1 - page.evaluate("() => window.navbenchView.drawn().frame")
            page.close()
        assert done["result"].ok, done["result"].reason
    finally:
        stop.set()
        if pacer.is_alive():
            pacer.join(timeout=10)
        listener.stop()
    assert first["robots"] and later["utime"] > first["utime"]
    assert later["frame"] > first["frame"]
    # one state per frame the page drew, always the newest: never more than the bus sent
    assert 0 < clock["received"] <= state.version
    assert state.received["SIM_TRUTH"] == state.version
    # what the page drew of what the bus sent (pytest -s shows it; docs/viewer.md quotes it)
    print(
        f"live: {state.version} SIM_TRUTH frames in {paced.get('wall_s', 0):.1f} s of wall "
        f"time, {clock['framesDrawn']} drawn by the page, the last drawn {lag} frames behind"
    )
    _shoot_the_recorded_run(browser, spec.out_dir)


def _shoot_the_recorded_run(browser, run_dir: Path) -> None:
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
    assert sum(1 for s in seen if s["robots"]) >= 10  # frame 0 may come before the robots
    utimes = [s["utime"] for s in seen]
    assert utimes == sorted(utimes) and utimes[-1] > utimes[0]
    assert ended and ended["view_command"] == f"./navbench view {out}"
    assert (Path(out) / "run.lcmlog").is_file()
    assert f"./navbench view {out}" in rest
