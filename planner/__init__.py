"""prefteach's planner: pure maths for learning and planning carrying preferences.

Public API (a contract other tools use): ``Context``, ``Trajectory`` (``N_SAMPLES`` states per plan,
``cumulative_arc_length(x)``), ``Weights``, ``plan`` /
``Plan``, ``learn``, ``coactive_update``, ``PARTS`` (what a demonstration teaches: ``"path"``,
``"velocity"`` or ``"both"``), ``LEARNERS`` (the update rules ``learn`` offers: ``"projected"``,
the default, and ``"paper"``), ``path_objective``, ``feature_counts``,
``path_features``, ``velocity_features``, ``NEAR_DISTANCE_M`` (d_c: the near/far split of the
velocity features, m), ``optimize_path``, ``optimize_velocity``,
``validate_demonstration``, ``optimize_path_multi`` (m middle waypoints), ``ToolEnvelope`` /
``ToolPart`` / ``TOOL`` (the gripper + held object the plans keep clear), ``ReachModel`` /
``GRIPPER_DOWN_REACH`` (where the arm reaches gripper-down: every plan sample stays there),
``ArmEnvelope`` / ``ARM`` (forearm and wrist boxes the plans also keep clear); modules
``planner.demonstrators`` (synthetic people), ``planner.metrics`` (evaluation) and
``planner.corrections`` (the repeated-corrections benchmark, imported by name); array type
aliases ``FloatArray`` / ``BoolArray`` / ``IntArray`` (also used by ``robot``).
No UI and no simulator imports here.
"""

from planner import demonstrators, metrics
from planner.arm import ARM, ArmEnvelope
from planner.arrays import BoolArray, FloatArray, IntArray
from planner.context import Context, load_scenario, scenario_names
from planner.exceptions import (
    InvalidContextError,
    InvalidInputError,
    InvalidTrajectoryError,
    InvalidWeightsError,
    OptimizationError,
    PlannerError,
    UnreachableContextError,
)
from planner.features import (
    FEATURE_SETS,
    NEAR_DISTANCE_M,
    FeatureParams,
    feature_counts,
    path_features,
    velocity_features,
)
from planner.learning import LEARNERS, PARTS, coactive_update, learn
from planner.multi_waypoint import optimize_path_multi
from planner.objective import path_objective
from planner.path_optimizer import SearchRegion, optimize_path
from planner.planning import Plan, plan
from planner.preprocess import validate_demonstration
from planner.reach import GRIPPER_DOWN_REACH, ReachModel
from planner.tool import TOOL, ToolEnvelope, ToolPart
from planner.trajectory import N_SAMPLES, Trajectory, cumulative_arc_length
from planner.velocity_optimizer import VelocityLimits, optimize_velocity
from planner.weights import Weights

__all__ = [
    "Context",
    "Trajectory",
    "cumulative_arc_length",
    "N_SAMPLES",
    "Weights",
    "Plan",
    "plan",
    "learn",
    "coactive_update",
    "PARTS",
    "LEARNERS",
    "path_objective",
    "feature_counts",
    "path_features",
    "velocity_features",
    "optimize_path",
    "optimize_velocity",
    "optimize_path_multi",
    "validate_demonstration",
    "FeatureParams",
    "FEATURE_SETS",
    "NEAR_DISTANCE_M",
    "SearchRegion",
    "VelocityLimits",
    "ToolEnvelope",
    "ToolPart",
    "TOOL",
    "ReachModel",
    "GRIPPER_DOWN_REACH",
    "ArmEnvelope",
    "ARM",
    "FloatArray",
    "BoolArray",
    "IntArray",
    "demonstrators",
    "metrics",
    "load_scenario",
    "scenario_names",
    "PlannerError",
    "InvalidInputError",
    "InvalidContextError",
    "InvalidTrajectoryError",
    "InvalidWeightsError",
    "OptimizationError",
    "UnreachableContextError",
]
