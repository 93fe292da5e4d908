"""prefteach's planner: pure maths for learning and planning carrying preferences.

Public API (a contract other tools use): ``Context``, ``Trajectory``, ``Weights``, ``plan``,
``learn``, ``path_objective``, ``feature_counts``. No UI and no simulator imports here.
"""

from planner.context import Context, load_scenario, scenario_names
from planner.exceptions import (
    InvalidContextError,
    InvalidInputError,
    InvalidTrajectoryError,
    InvalidWeightsError,
    OptimizationError,
    PlannerError,
)
from planner.trajectory import Trajectory

__all__ = [
    "Context",
    "Trajectory",
    "load_scenario",
    "scenario_names",
    "PlannerError",
    "InvalidInputError",
    "InvalidContextError",
    "InvalidTrajectoryError",
    "InvalidWeightsError",
    "OptimizationError",
]
