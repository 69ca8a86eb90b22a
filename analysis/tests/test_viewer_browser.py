"""The viewer in a real browser (issue 16 §5): Playwright driving Debian's chromium,
headless. The page's test hook (window.navbenchView) returns what was drawn; it is
checked against the log. Screenshots go to build/test-artifacts/viewer/."""

from __future__ import annotations

import contextlib
import shutil
from pathlib import Path

import numpy as np
import pytest
from navbench import paths
from navbench.analysis import logs
from navbench.viewer import index as run_index
from navbench.viewer import server
from viewer_runs import CRASH_UTIME, CRASH_XY, crash_run, serving

ARTIFACTS = paths.build_dir() / "test-artifacts" / "viewer"
CHROMIUM_NAMES = ("chromium", "chromium-browser")


def chromium_path() -> str:
    for name in CHROMIUM_NAMES:
        found = shutil.which(name)
        if found:
            return found
    return ""


@contextlib.contextmanager
def launched_chromium():
    """Debian's chromium, headless, through Playwright; skips (saying why) only when
    Playwright is missing or chromium is missing or cannot start."""
    sync_api = pytest.importorskip("playwright.sync_api", reason="playwright is not installed")
    executable = chromium_path()
    if not executable:
        pytest.skip("Debian's chromium is not installed (./navbench setup installs it)")
    with sync_api.sync_playwright() as p:
        try:
            chromium = p.chromium.launch(
                executable_path=executable, headless=True, args=["--no-sandbox"]
            )
        except Exception as error:  # noqa: BLE001 - the one reason to skip, said once
            pytest.skip(f"chromium ({executable}) cannot start here: {error}")
        try:
            yield chromium
        finally:
            chromium.close()


@pytest.fixture(scope="module")
def browser():
    with launched_chromium() as chromium:
        yield chromium


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("viewer-browser") / "run"
    crash_run(folder, tasks=4)
    return folder


@pytest.fixture(scope="module")
def frames(run_dir):
    return logs.read_frames(run_dir / "run.lcmlog")


@pytest.fixture
def page(browser, run_dir):
    viewer = server.Viewer(index=run_index.open_index(run_dir))
    with serving(viewer) as (base, _):
        page = browser.new_page(viewport={"width": 1400, "height": 850})
        errors = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(base)
        page.wait_for_function("window.navbenchView && window.navbenchView.ready")
        page.evaluate("() => window.navbenchView.ready")
        page.base_url = base
        yield page
        page.close()
        assert errors == [], errors


def shot(page, name: str) -> Path:
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    path = ARTIFACTS / f"{name}.png"
    page.screenshot(path=str(path))
    return path


def drawn_at(page, utime: int):
    return page.evaluate(
        "async (u) => { await window.navbenchView.seek(u); return window.navbenchView.drawn(); }",
        int(utime),
    )


def test_drawn_robots_are_sim_truth_within_1mm(page, frames):
    truth = frames.truth
    times = np.unique(truth["utime"].to_numpy())
    for t in (times[3], times[len(times) // 3] + 7, times[-5]):
        drawn = drawn_at(page, int(t))
        expected_u = int(times[times <= t].max())
        assert drawn["utime"] == expected_u
        rows = truth[truth["utime"] == expected_u]
        robots = {(r["team"], r["id"]): r for r in drawn["robots"]}
        assert len(robots) == len(rows)
        scale, centre = drawn["scale"], drawn["centre"]
        width = page.evaluate("() => document.getElementById('field').clientWidth")
        for r in rows.itertuples():
            mine = robots[(r.team, r.id)]
            assert abs(mine["x"] - r.x) <= 1e-3 and abs(mine["y"] - r.y) <= 1e-3
            # and drawn there: the screen position is the field position through the view
            assert mine["px"] == pytest.approx(width / 2 + (r.x - centre["x"]) * scale, abs=0.5)
    shot(page, "robots")


def test_scrubbing_to_a_task_start_shows_its_first_plan(page, frames):
    run = page.evaluate("() => window.navbenchView.run()")
    task = run["tasks"][2]
    drawn = page.evaluate(
        "async (id) => { await window.navbenchView.selectTask(id); "
        "return window.navbenchView.drawn(); }",
        task["task_id"],
    )
    tel = frames.telemetry
    first = tel[tel["task_id"] == task["task_id"]].iloc[0]
    assert drawn["plan"]["task_id"] == task["task_id"]
    assert drawn["plan"]["utime"] == int(first["utime"])
    start, count = int(first["sample_start"]), int(first["num_samples"])
    assert drawn["plan"]["samples"] == count
    assert drawn["plan"]["first"] == pytest.approx(list(frames.samples[start][1:3]), abs=1e-5)
    last = frames.samples[start + count - 1][1:3]
    assert drawn["plan"]["last"] == pytest.approx(list(last), abs=1e-5)
    assert drawn["selected"] == f"{task['team']}:{task['robot_id']}"
    # the obstacles that cycle planned around (logs after issue 17; older logs have none)
    obstacles = getattr(frames, "obstacles", None)
    row = int(np.flatnonzero(tel["task_id"].to_numpy() == task["task_id"])[0])
    expected = 0 if obstacles is None else int((obstacles["telemetry_row"] == row).sum())
    assert drawn["obstacles"] == expected
    # the timeline marks the task's start where the seek went
    starts = [m for m in drawn["timeline"] if m["kind"] == "start"]
    assert task["start_utime"] in [m["utime"] for m in starts]
    shot(page, "task-start")


def test_a_crash_shows_a_marker_at_its_time(page):
    before = drawn_at(page, CRASH_UTIME - 100_000)
    assert not [m for m in before["markers"] if m["type"] == "BOT_CRASH_UNIQUE"]
    drawn = drawn_at(page, CRASH_UTIME + 20_000)
    crashes = [m for m in drawn["markers"] if m["type"] == "BOT_CRASH_UNIQUE"]
    assert [(m["utime"], m["x"], m["y"]) for m in crashes] == [(CRASH_UTIME, *CRASH_XY)]
    on_timeline = [m for m in drawn["timeline"] if m["kind"] == "BOT_CRASH_UNIQUE"]
    assert [m["utime"] for m in on_timeline] == [CRASH_UTIME]
    shot(page, "crash")


def test_step_play_follow_and_dispersion(page):
    run = page.evaluate("() => window.navbenchView.run()")
    first = drawn_at(page, run["first_utime"] + 1_000_000)
    stepped = page.evaluate(
        "async () => { await window.navbenchView.step(1); return window.navbenchView.drawn(); }"
    )
    assert stepped["frame"] == first["frame"] + 1
    back = page.evaluate(
        "async () => { await window.navbenchView.step(-1); return window.navbenchView.drawn(); }"
    )
    assert back["frame"] == first["frame"]
    page.evaluate(
        "async (id) => { await window.navbenchView.selectTask(id); }", run["tasks"][0]["task_id"]
    )
    drawn = page.evaluate("async () => window.navbenchView.setDispersion(true)")
    assert drawn["dispersion"]["task_id"] == run["tasks"][0]["task_id"]
    assert drawn["dispersion"]["cells"] > 0
    followed = page.evaluate("() => window.navbenchView.setFollow(true)")
    robot = next(r for r in followed["robots"] if f"{r['team']}:{r['id']}" == followed["selected"])
    assert followed["centre"] == pytest.approx({"x": robot["x"], "y": robot["y"]})
    shot(page, "dispersion")
    page.evaluate("() => window.navbenchView.play(8)")
    page.wait_for_function(
        f"() => window.navbenchView.drawn().utime > {followed['utime'] + 500_000}", timeout=20_000
    )
    page.evaluate("() => window.navbenchView.pause()")


def test_a_missing_task_is_a_clear_error_on_the_page(browser, run_dir):
    viewer = server.Viewer(index=run_index.open_index(run_dir))
    with serving(viewer) as (base, _):
        page = browser.new_page()
        page.goto(base + "#task=999")
        page.wait_for_function("document.getElementById('status').dataset.state === 'error'")
        assert "no task 999" in page.inner_text("#status")
        page.close()
