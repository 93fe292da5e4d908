"""Tabs that never sign in, in a process of their own: some left open at the sign-in page, then a
burst of reloads (connect, wait for the sign-in page, disconnect), as a forgotten lab browser or a
flaky network makes them. The bench case ``unsigned_tabs`` (:mod:`app.bench.tabs`) runs them beside
participants who work, to show that such tabs cost those participants nothing.
"""

from __future__ import annotations

import time
from typing import Any

from app import ui_labels
from app.client.connection import ViserConnection
from app.client.lookups import first_shown


def at_sign_in_page(url: str, timeout: float) -> ViserConnection:
    """A tab opened at ``url`` and shown the sign-in page (which it never answers).

    Example (``server_url``: a running ``prefteach serve``):
        >>> tab = at_sign_in_page(server_url, 30.0)
        >>> tab.read(lambda m: m.state) is None   # nobody signed in on it
        True
        >>> tab.close()
    """
    conn = ViserConnection(url, timeout=timeout).open()
    try:
        conn.wait_for(lambda m: first_shown(m, ui_labels.PARTICIPANT_ID), "the sign-in page")
    except BaseException:
        conn.close()
        raise
    return conn


def unsigned_crowd(url: str, tabs: int, reconnects: int, rate_hz: float, timeout: float, signals: Any) -> dict:
    """The whole crowd (run in its own process). Opens ``tabs`` tabs, says how many on ``ready``,
    waits for ``start``, makes ``reconnects`` reloads at most ``rate_hz`` a second, then keeps its
    tabs open until ``leave``. Returns ``{"open", "reconnects", "reconnect_s", "errors"}``."""
    ready, start, leave = signals
    opened: list[ViserConnection] = []
    errors: list[str] = []
    out: dict[str, Any] = {"open": 0, "reconnects": 0, "reconnect_s": 0.0, "errors": errors}
    try:
        for _ in range(tabs):
            try:
                opened.append(at_sign_in_page(url, timeout))
            except Exception as exc:  # noqa: BLE001 - a tab that could not open is a figure, not the end
                errors.append(f"open: {type(exc).__name__}: {exc}")
        out["open"] = len(opened)
        ready.put(len(opened))
        start.wait(timeout)
        started = time.perf_counter()
        for k in range(reconnects):
            time.sleep(max(0.0, started + k / rate_hz - time.perf_counter()))
            try:
                at_sign_in_page(url, timeout).close()
                out["reconnects"] += 1
            except Exception as exc:  # noqa: BLE001 - counted as not reconnected
                errors.append(f"reconnect: {type(exc).__name__}: {exc}")
        out["reconnect_s"] = round(time.perf_counter() - started, 2)
        leave.wait(timeout)
    finally:
        for conn in opened:
            conn.close()
    return out
