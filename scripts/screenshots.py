"""Screenshots of the app as participants and the experimenter see it, into one folder.

    bash scripts/screenshots OUT_DIR

Starts the teaching app on a free port with a fresh study database, then, in Debian's Chromium
(software WebGL: expect a minute or two):

- ``1-sign-in.png``: a participant's sign-in page;
- ``2-step.png``: the first step of experiment 1 (title, progress line, instructions, Status);
- ``3-likert.png``: the rating page after the robot executed its first plan (that participant is
  brought there over the protocol first, by the headless client);
- ``4-dashboard.png``: the experimenter's dashboard, opened with the experimenter link.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import sys
import tempfile
from pathlib import Path

import numpy as np

WAIT_MS = 120_000
VIEWPORT = {"width": 1280, "height": 800}


def _row(page, label: str):
    """The GUI row whose label is ``label`` (viser's <label> is not bound to its input)."""
    return page.locator("div.mantine-Flex-root", has=page.locator("label", has_text=label)).first


def _new_page(browser):
    """A page in a context of its own (as ``browser.new_page``), whose every wait, click and shot has WAIT_MS."""
    context = browser.new_context(viewport=VIEWPORT)
    context.set_default_timeout(WAIT_MS)  # software WebGL on a busy machine: 30 s was seen to run out
    return context.new_page()


def _wait_status(page, label: str, starts: str) -> None:
    page.wait_for_function(
        "([label, starts]) => [...document.querySelectorAll('label')].some((l) => l.textContent === label"
        " && l.closest('div.mantine-Flex-root').querySelector('textarea').value.startsWith(starts))",
        arg=[label, starts],
        timeout=WAIT_MS,
    )


def _to_the_likert_page(url: str, participant: str) -> None:
    """Take ``participant`` through experiment 1's demonstrations to its first executed plan."""
    from app.client.headless import HeadlessClient
    from planner import load_scenario
    from planner.synthetic import PRESETS

    demo = PRESETS["far-high"].demonstrate(load_scenario("scenario-1"), np.random.default_rng(1))
    with HeadlessClient(url, participant, timeout=120, speed=4.0) as client:
        client.continue_()
        client.demonstrate(demo, "path")
        client.learn("path")
        client.set_speeds(0.06, 0.25)
        client.learn("velocity")  # learning plans at once: the review step starts with a plan
        client.execute(speed=4)


def take(out: Path) -> list[Path]:
    from playwright.sync_api import sync_playwright

    from app import ui_labels
    from app.client.chromium import launch_chromium
    from app.web.server import TeachingServer

    out.mkdir(parents=True, exist_ok=True)
    shots: list[Path] = []
    tmp = tempfile.TemporaryDirectory()
    with contextlib.redirect_stdout(io.StringIO()):  # viser's banner
        server = TeachingServer(Path(tmp.name) / "study.sqlite", port=0)
    try:
        server.warmed_up.wait(60)
        _to_the_likert_page(server.url, "P02")
        with sync_playwright() as p:
            browser = launch_chromium(p)
            try:

                def shot(page, name: str) -> None:
                    page.wait_for_timeout(4000)  # meshes arrive and render at software speed
                    path = out / name
                    page.screenshot(path=str(path))
                    shots.append(path)

                page = _new_page(browser)
                page.goto(server.url)
                _row(page, ui_labels.PARTICIPANT_ID).locator("input").fill("P01", timeout=WAIT_MS)
                shot(page, "1-sign-in.png")
                page.get_by_role("button", name=ui_labels.SIGN_IN).click()
                _wait_status(page, ui_labels.STATUS, ui_labels.signed_in("P01"))
                page.get_by_role("button", name=ui_labels.CONTINUE).click()
                _wait_status(page, ui_labels.STATUS, "Step 1 of 13 done")
                shot(page, "2-step.png")  # P01's tab stays open: the dashboard shows it as open

                likert = _new_page(browser)
                likert.goto(server.url)
                _row(likert, ui_labels.PARTICIPANT_ID).locator("input").fill("P02", timeout=WAIT_MS)
                likert.get_by_role("button", name=ui_labels.SIGN_IN).click()
                likert.get_by_role("button", name=ui_labels.LIKERT_NEXT).wait_for(timeout=WAIT_MS)
                first = likert.locator(
                    "div.mantine-Flex-root", has=likert.get_by_text("The robot accomplished the task well", exact=True)
                ).last
                first.get_by_role("button", name="6", exact=True).click(timeout=WAIT_MS)
                shot(likert, "3-likert.png")
                likert.close()

                desk = _new_page(browser)
                desk.goto(server.experimenter_url)
                _row(desk, ui_labels.NEW_IDS_COUNT).locator("input").fill("3", timeout=WAIT_MS)
                desk.get_by_role("button", name=ui_labels.CREATE_IDS).click(timeout=WAIT_MS)
                desk.get_by_text("Created P03, P04, P05").wait_for(timeout=WAIT_MS)
                shot(desk, "4-dashboard.png")
            finally:
                browser.close()
    finally:
        with contextlib.redirect_stdout(io.StringIO()):
            server.stop()
        tmp.cleanup()
    return shots


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path, help="folder for the PNG files (created if needed)")
    args = parser.parse_args(argv)
    for path in take(args.out):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
