"""One real browser (Debian's Chromium, software WebGL): a participant through experiment 1's first
scenario, and who may open what.

The participant sees the arm and reads the step title, the progress line and the Status at every
step; drags the gizmo with the mouse (points projected with the page's own camera) for the path,
sets the speed sliders, learns, executes, fills the Likert page and continues to scenario 2. Their
page has no experimenter function; the experimenter link lists them and exports; a wrong secret
gets nothing. Timing is asserted elsewhere (protocol client, ``prefteach bench``): SwiftShader
renders 2–3 frames per second, so every wait here is generous.
"""

from __future__ import annotations

import io
import sqlite3
import zipfile

import numpy as np
import pytest

from app import ui_labels
from app.client.chromium import launch_chromium
from app.web.scene.arm_view import HANDLE_SCALE
from app.web.server import TeachingServer
from planner import load_scenario

pytestmark = [pytest.mark.browser, pytest.mark.e2e]
WAIT_MS = 90_000

# Screen point of a point given in the drag handle's own frame, through the page's camera.
_PROJECT = f"""([x, y, z]) => {{
  const m = window.__viserMutable;
  const key = Object.keys(m.nodeRefFromName).find((k) => k.endsWith("{ui_labels.HANDLE_NODE}") && m.nodeRefFromName[k]);
  const obj = m.nodeRefFromName[key];
  obj.updateWorldMatrix(true, false);
  const p = obj.localToWorld(new obj.position.constructor(x, y, z)).project(m.camera);
  const r = m.canvas.getBoundingClientRect();
  return [r.left + (p.x + 1) / 2 * r.width, r.top + (1 - p.y) / 2 * r.height];
}}"""


@pytest.fixture()
def server(tmp_path):
    srv = TeachingServer(tmp_path / "study.sqlite", port=0)
    yield srv
    srv.stop()


def _row(page, label: str):
    """The GUI row whose label is ``label`` (viser's <label> is not bound to its input)."""
    return page.locator("div.mantine-Flex-root", has=page.locator("label", has_text=label)).first


def _status(page) -> str:
    return _row(page, ui_labels.STATUS).locator("textarea").input_value()


def _heading(page, title: str, progress: str) -> None:
    """The panel's heading shows the step's plain title and its progress line."""
    page.get_by_text(title, exact=True).wait_for(timeout=WAIT_MS)
    page.get_by_text(progress, exact=True).wait_for(timeout=WAIT_MS)


def _wait_status(page, starts: str) -> str:
    page.wait_for_function(
        "([label, starts]) => [...document.querySelectorAll('label')].some((l) => l.textContent === label"
        " && l.closest('div.mantine-Flex-root').querySelector('textarea').value.startsWith(starts))",
        arg=[ui_labels.STATUS, starts],
        timeout=WAIT_MS,
    )
    return _status(page)


def _drag_axis(page, axis: int, distance: float) -> None:
    """Press the handle's ``axis`` arrow at 0.8 × its length, move ``distance`` (m) along it, release."""
    grab = np.zeros(3)
    grab[axis] = 0.8 * HANDLE_SCALE
    to = grab.copy()
    to[axis] += distance
    x0, y0 = page.evaluate(_PROJECT, grab.tolist())
    x1, y1 = page.evaluate(_PROJECT, to.tolist())
    page.mouse.move(x0, y0)
    page.mouse.down()
    page.mouse.move(x1, y1, steps=3)  # each move costs ~1 s of software rendering: few, long steps
    page.wait_for_timeout(300)
    page.mouse.up()
    page.wait_for_timeout(2000)  # the compliant arm catches up with the hand; the handle returns to it


def _demonstrate_path(page, ctx) -> str:
    """Start, drag up above the bag and then across to the goal (along the handle's own axes), stop."""
    page.get_by_role("button", name=ui_labels.START_DEMO).click()
    _wait_status(page, "Recording a path demonstration")
    page.wait_for_timeout(2000)
    _drag_axis(page, 2, float(ctx.goal[2] - ctx.start[2]))
    _drag_axis(page, 1, float(ctx.goal[1] - ctx.start[1]))
    page.get_by_role("button", name=ui_labels.STOP_DEMO).click()
    return _wait_status(page, "Demonstration")


def _scene_is_drawn(png: bytes) -> bool:
    """The 3-D area (left of the control panel) shows more than a blank background."""
    import matplotlib.image as mpimg

    img = mpimg.imread(io.BytesIO(png), format="png")[:, :650, :3]
    distinct = len(np.unique((img * 255).astype(np.uint8).reshape(-1, 3), axis=0))
    return float(img.std()) > 0.05 and distinct > 500


def test_a_participant_takes_scenario_1_and_only_the_experimenter_link_opens_the_dashboard(server, tmp_path):
    from playwright.sync_api import sync_playwright

    ctx = load_scenario("scenario-1")
    experimenter_only = (ui_labels.FREE_PLAY, ui_labels.DASHBOARD_TAB, ui_labels.EXPORT_ALL, ui_labels.SKIP_STEP)
    with sync_playwright() as p:
        browser = launch_chromium(p)
        try:
            page = browser.new_page(viewport={"width": 1100, "height": 700})
            page.goto(server.url)
            _row(page, ui_labels.PARTICIPANT_ID).locator("input").fill("B01", timeout=WAIT_MS)
            page.get_by_role("button", name=ui_labels.SIGN_IN).click()
            _wait_status(page, "Signed in as B01. Drag the arrows")
            _heading(page, "Getting started · get to know the robot", "Step 1 of 13")
            page.wait_for_timeout(3000)  # meshes arrive and render at software speed
            shot = page.screenshot()
            (tmp_path / "scene.png").write_bytes(shot)
            assert _scene_is_drawn(shot)

            page.get_by_role("button", name=ui_labels.CONTINUE).click()
            _wait_status(page, "Step 1 of 13 done. Now step 2 of 13: Experiment 1 · scenario 1 of 3 · show the path")
            _heading(page, "Experiment 1 · scenario 1 of 3 · show the path you like", "Step 2 of 13")
            status = _demonstrate_path(page, ctx)
            if status.startswith("Demonstration rejected"):  # a drag lost at 2 fps: try again, as a person would
                status = _demonstrate_path(page, ctx)
            assert status.startswith("Demonstration recorded"), status
            page.get_by_role("button", name=ui_labels.LEARN).click()
            _wait_status(page, "Learned from your path demonstration. Now step 3 of 13: Experiment 1 · scenario 1")
            _heading(page, "Experiment 1 · scenario 1 of 3 · show the speed you like", "Step 3 of 13")

            page.get_by_role("button", name=ui_labels.USE_SLIDER_SPEEDS).click()
            _wait_status(page, "Slider speeds ready")
            page.get_by_role("button", name=ui_labels.LEARN).click()
            status = _wait_status(page, "Learned from your velocity demonstration.")
            assert "Now step 4 of 13: Experiment 1 · scenario 1 of 3 · watch, rate and correct the robot." in status
            assert status.endswith("Press Execute to watch the robot carry out its plan."), status
            _heading(page, "Experiment 1 · scenario 1 of 3 · watch, rate and correct the robot", "Step 4 of 13")
            page.get_by_role("button", name="4×", exact=True).click()
            page.get_by_text(ui_labels.execution_speed_label("4×")).wait_for(timeout=WAIT_MS)
            page.get_by_role("button", name=ui_labels.EXECUTE).click()
            status = _wait_status(page, "The robot carried out its plan at 4× speed")
            assert status.endswith("Please rate what you just saw on the page that opened."), status

            statements = next(iter(server.participants.values())).state["statements"]
            for statement in statements:
                group = page.locator("div.mantine-Flex-root", has=page.get_by_text(statement, exact=True)).last
                group.get_by_role("button", name="5", exact=True).click(timeout=WAIT_MS)
            for statement in statements:  # each item's label now shows the choice
                page.get_by_text(ui_labels.likert_label(statement, "5")).wait_for(timeout=WAIT_MS)
            page.get_by_role("button", name=ui_labels.LIKERT_NEXT).click()
            _wait_status(page, "Thank you, your ratings are saved. Correct the robot with a new path demonstration")
            page.get_by_role("button", name=ui_labels.CONTINUE).click()
            status = _wait_status(page, "Step 4 of 13 done. Now step 5 of 13: Experiment 1 · scenario 2 of 3")
            assert status.endswith("Press Plan to see the robot's plan."), status
            _heading(page, "Experiment 1 · scenario 2 of 3 · watch, rate and correct the robot", "Step 5 of 13")
            for label in experimenter_only:  # the participant's page never had any experimenter function
                assert page.get_by_text(label, exact=True).count() == 0, label
            page.close()

            desk = browser.new_page(viewport={"width": 1100, "height": 700})
            desk.goto(server.experimenter_url)
            desk.get_by_role("tab", name=ui_labels.DASHBOARD_TAB).wait_for(timeout=WAIT_MS)
            row = desk.locator("tr", has=desk.get_by_text("B01", exact=True))
            row.get_by_text("Step 5 of 13").wait_for(timeout=WAIT_MS)
            with desk.expect_download(timeout=WAIT_MS) as download:
                desk.get_by_role("button", name=ui_labels.EXPORT_ALL).click()
            assert "participants.csv" in zipfile.ZipFile(download.value.path()).namelist()
            desk.close()

            wrong = browser.new_page(viewport={"width": 1100, "height": 700})
            wrong.goto(ui_labels.experimenter_link(server.url, "a-wrong-secret-0123456789"))
            wrong.get_by_text(ui_labels.INVALID_LINK).wait_for(timeout=WAIT_MS)
            for label in (ui_labels.PARTICIPANT_ID, *experimenter_only):
                assert wrong.get_by_text(label, exact=True).count() == 0, label
        finally:
            browser.close()
    with sqlite3.connect(server.db_path) as conn:
        demos = conn.execute("SELECT kind FROM demonstrations WHERE participant = 'B01' ORDER BY id").fetchall()
        ratings = conn.execute("SELECT statement, value FROM likert WHERE participant = 'B01'").fetchall()
    assert demos == [("path",), ("velocity",)]
    assert sorted(ratings) == sorted((s, 5) for s in statements) and len(ratings) == 3
