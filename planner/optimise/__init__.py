"""Planning: the optimal path for learned weights, then the optimal speeds along it.

The paper's two stages. The path: p* = argmax J(p) over the search region, global by a screened
lattice and compass refinement, then exact SLSQP solves (one middle waypoint; m waypoints refine the
one-waypoint optimum jointly). The velocity: the speeds along that path that maximise the velocity
reward under the arm's speed and acceleration limits. ``plan`` runs both; ``replan`` runs both
from the arm's moving state (position and velocity) to rest at the goal.
"""

from planner.optimise.multi_waypoint import MAX_WAYPOINTS, optimize_path_multi
from planner.optimise.path_optimizer import PathSolution, optimize_path
from planner.optimise.planning import Plan, plan
from planner.optimise.region import DEFAULT_REGION, SearchRegion
from planner.optimise.replan import replan
from planner.optimise.velocity_optimizer import LIMITS, VelocityLimits, optimize_velocity

__all__ = [
    "DEFAULT_REGION",
    "LIMITS",
    "MAX_WAYPOINTS",
    "PathSolution",
    "Plan",
    "SearchRegion",
    "VelocityLimits",
    "optimize_path",
    "optimize_path_multi",
    "optimize_velocity",
    "plan",
    "replan",
]
