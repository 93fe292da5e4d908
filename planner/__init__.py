"""prefteach's planner: pure maths for learning and planning carrying preferences.

Public API (a contract other tools use): ``Context``, ``Trajectory`` (``N_SAMPLES`` states per plan,
``cumulative_arc_length(x)``), ``Weights``, ``plan`` / ``Plan``, ``replan`` (a plan from the arm's
moving state), ``learn``, ``Push`` / ``learn_from_push`` (a push during execution, read as a
deformation), ``Belief`` / ``Question`` (posterior samples over the weights and the comparison
question they ask), ``coactive_update``, ``PARTS`` (what a demonstration teaches: ``"path"``,
``"velocity"`` or ``"both"``), ``LEARNERS`` (the update rules ``learn`` offers: ``"projected"``, the
default, ``"paper"`` and ``"belief"``), ``path_objective``, ``feature_counts``, ``path_features``,
``velocity_features``, ``NEAR_DISTANCE_M`` (d_c: the near/far split of the velocity features, m),
``optimize_path``, ``optimize_velocity``, ``validate_demonstration``, ``optimize_path_multi`` (m
middle waypoints), ``ToolEnvelope`` / ``ToolPart`` / ``TOOL`` (the gripper + held object the plans
keep clear), ``ReachModel`` / ``GRIPPER_DOWN_REACH`` (where the arm reaches gripper-down: every plan
sample stays there), ``ArmEnvelope`` / ``ARM`` (forearm and wrist boxes the plans also keep clear);
modules ``planner.demonstrators`` (synthetic people) and ``planner.metrics`` (evaluation); array
type aliases ``FloatArray`` / ``BoolArray`` / ``IntArray`` (also used by ``robot``).
No UI and no simulator imports here.

The wings, one idea each, each with a face (its ``__init__``) that lists its public names, layered
bottom-up (import-linter checks it): ``model`` (context, trajectory, reach, the spline), ``reward``
(features, weights, objective, evaluation), ``optimise`` (path, then velocity) beside ``baselines``
(DMP, PHI), ``learning`` (incremental updates), ``synthetic`` (people), ``bench``. The root keeps
only what every wing shares: ``arrays``, ``exceptions`` and the private ``_ops`` / ``_validate``.
"""

from planner.arrays import BoolArray, FloatArray, IntArray
from planner.exceptions import (
    InvalidBeliefError,
    InvalidContextError,
    InvalidInputError,
    InvalidQuestionError,
    InvalidTrajectoryError,
    InvalidWeightsError,
    OptimizationError,
    PlannerError,
    UnreachableContextError,
)
from planner.learning import (
    LEARNERS,
    PARTS,
    Belief,
    Push,
    Question,
    coactive_update,
    learn,
    learn_from_push,
    validate_demonstration,
)
from planner.model import (
    ARM,
    GRIPPER_DOWN_REACH,
    N_SAMPLES,
    TOOL,
    ArmEnvelope,
    Context,
    ReachModel,
    ToolEnvelope,
    ToolPart,
    Trajectory,
    cumulative_arc_length,
    load_scenario,
    scenario_names,
)
from planner.optimise import (
    Plan,
    SearchRegion,
    VelocityLimits,
    optimize_path,
    optimize_path_multi,
    optimize_velocity,
    plan,
    replan,
)
from planner.reward import (
    FEATURE_SETS,
    NEAR_DISTANCE_M,
    FeatureParams,
    Weights,
    feature_counts,
    metrics,
    path_features,
    path_objective,
    velocity_features,
)
from planner.synthetic import demonstrators

__all__ = [
    "Context",
    "Trajectory",
    "cumulative_arc_length",
    "N_SAMPLES",
    "Weights",
    "Plan",
    "plan",
    "replan",
    "learn",
    "Push",
    "learn_from_push",
    "Belief",
    "Question",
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
    "InvalidBeliefError",
    "InvalidQuestionError",
    "OptimizationError",
    "UnreachableContextError",
]
