"""Headless participant client: drives a running ``prefteach serve`` over viser's websocket protocol.

Layers, bottom up: :mod:`~app.client.wire` (wire frames, viser's own message classes),
:mod:`~app.client.mirror` (what a browser tab would show), :mod:`~app.client.connection` (one
websocket plus its reader thread), :mod:`~app.client.headless` (``HeadlessClient``: what a
participant does), :mod:`~app.client.script` (JSON scripts), :mod:`~app.client.pilot` (many
simulated participants at once).
"""

from app.client.headless import HeadlessClient

__all__ = ["HeadlessClient"]
