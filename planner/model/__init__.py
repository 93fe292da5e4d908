"""The task and the trajectory model: what a scene is, what a trajectory is, where the arm reaches.

A context (start, goal, obstacle, table; metres, world frame), the timed trajectory that crosses
package boundaries, the held tool's and the arm's envelopes the plans keep clear, the gripper-down
reach, and the trajectory model ξ = f(p): clamped cubic splines through one (the paper's) or m
middle waypoints. Everything above (reward, optimise, learning, …) is built on these.
"""

from planner.model.arm import ARM, ArmEnvelope
from planner.model.context import Context, load_scenario, scenario_names
from planner.model.path_model import sample_path, sample_path_multi
from planner.model.reach import GRIPPER_DOWN_REACH, ReachModel, require_reachable
from planner.model.tool import TOOL, ToolEnvelope, ToolPart
from planner.model.trajectory import N_SAMPLES, Trajectory, arclength_points, cumulative_arc_length

__all__ = [
    "ARM",
    "ArmEnvelope",
    "Context",
    "GRIPPER_DOWN_REACH",
    "N_SAMPLES",
    "ReachModel",
    "TOOL",
    "ToolEnvelope",
    "ToolPart",
    "Trajectory",
    "arclength_points",
    "cumulative_arc_length",
    "load_scenario",
    "require_reachable",
    "sample_path",
    "sample_path_multi",
    "scenario_names",
]
