"""The comparison study's baselines: a DMP with a potential field, and PHI (physical corrections).

Neither learns separate path and velocity preferences: the DMP reproduces one demonstration's
shape and timing, PHI learns feature weights from corrections within a task (``FeatureSet`` says
which features it sees: the original study's or ours).
"""

from planner.baselines.dmp import DMP, DynamicPotentialField
from planner.baselines.phi import PhiConfig, PhiPlanner, PhiResult, phi_learn, phi_plan
from planner.baselines.phi_features import FeatureSet, original_features, our_features

__all__ = [
    "DMP",
    "DynamicPotentialField",
    "FeatureSet",
    "PhiConfig",
    "PhiPlanner",
    "PhiResult",
    "original_features",
    "our_features",
    "phi_learn",
    "phi_plan",
]
