"""The server builds the planner's CasADi functions and loads the arm's meshes at start, so neither the
first Learn nor the first sign-in pays for it."""

from __future__ import annotations

from app.web.scene.arm_view import shared_urdf
from app.web.server import TeachingServer
from planner.optimise.local_solve import combined_function
from planner.reward.objective import casadi_functions


def test_server_start_warms_up_the_planner(tmp_path):
    casadi_functions.cache_clear()  # as in a fresh process: nothing built yet
    combined_function.cache_clear()  # (built from casadi_functions, so it must go too)
    shared_urdf.cache_clear()
    server = TeachingServer(tmp_path / "study.sqlite", port=0)
    try:
        assert server.warmed_up.wait(timeout=120)
        # built without any participant planning
        assert casadi_functions.cache_info().currsize >= 1 and combined_function.cache_info().currsize >= 1
        assert shared_urdf.cache_info().currsize == 1  # loaded before any tab signed in
    finally:
        server.stop()
