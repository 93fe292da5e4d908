"""A real browser (Debian's Chromium) against the guarded port: the study's own page connects and
sends only the kinds of message the allow-list holds; a page of another site cannot open its
websocket (the headers against framing are checked over HTTP in tests/app/web/test_network_guard.py)."""

from __future__ import annotations

import http.server
import logging
import threading

import pytest

from app import ui_labels
from app.web.server import TeachingServer
from tests.e2e.chromium import launch_chromium

pytestmark = [pytest.mark.browser, pytest.mark.e2e]
WAIT_MS = 90_000


@pytest.fixture()
def server(tmp_path):
    srv = TeachingServer(tmp_path / "study.sqlite", port=0)
    yield srv
    srv.stop()


@pytest.fixture()
def foreign_site():
    """Another web site on this machine (another port), whose page tries to open the study's websocket."""
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), _BlankPage)
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()


class _BlankPage(http.server.BaseHTTPRequestHandler):
    def do_GET(self) -> None:  # noqa: N802 - http.server's name
        body = b"<!doctype html><title>elsewhere</title>"
        self.send_response(200)
        self.send_header("Content-Type", "text/html")
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)

    def log_message(self, *args: object) -> None:
        pass


_OPEN_SOCKET = """(url) => new Promise((done) => {
  const ws = new WebSocket(url, ["viser-v" + "%s"]);
  const got = [];
  ws.onmessage = (e) => got.push(e.data);
  ws.onopen = () => done("opened");
  ws.onclose = () => done(got.length ? "messages" : "closed");
})"""


def test_the_own_page_connects_and_another_site_s_page_gets_nothing(server, foreign_site, caplog):
    import viser
    from playwright.sync_api import sync_playwright

    caplog.set_level(logging.WARNING)
    ws_url = f"ws://127.0.0.1:{server.port}"
    with sync_playwright() as p:
        browser = launch_chromium(p)
        try:
            page = browser.new_page(viewport={"width": 1100, "height": 700})
            page.goto(server.url)
            page.get_by_text(ui_labels.PARTICIPANT_ID).first.wait_for(timeout=WAIT_MS)
            box = page.locator("canvas").first.bounding_box()
            page.mouse.move(box["x"] + 300, box["y"] + 300)
            page.mouse.down()
            page.mouse.move(box["x"] + 400, box["y"] + 320, steps=10)  # the camera moves: camera messages
            page.mouse.up()
            assert server.guard.open_connections == 1
            elsewhere = browser.new_page()
            elsewhere.goto(foreign_site)
            assert elsewhere.evaluate(_OPEN_SOCKET % viser.__version__, ws_url) == "closed"
        finally:
            browser.close()
    assert not [r for r in caplog.records if "dropped a" in r.getMessage()]  # the page sends only allowed kinds
    assert any("not this server's" in r.getMessage() for r in caplog.records)
