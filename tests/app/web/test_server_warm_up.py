"""The server builds the planner's CasADi functions at start, so the first Learn does not pay for it."""

from __future__ import annotations

from app.web.server import TeachingServer
from planner.objective import casadi_functions


def test_server_start_warms_up_the_planner(tmp_path):
    casadi_functions.cache_clear()  # as in a fresh process: nothing built yet
    server = TeachingServer(tmp_path / "study.sqlite", port=0)
    try:
        assert server.warmed_up.wait(timeout=120)
        assert casadi_functions.cache_info().currsize >= 1  # built without any participant planning
    finally:
        server.stop()
