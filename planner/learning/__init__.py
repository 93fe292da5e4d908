"""Learning the weights from demonstrations, one at a time (incremental IRL).

A demonstration is checked and resampled, then the weights move toward it: the paper's coactive
update θ ← θ + α(Φ(ξ_demo) − Φ(ξ_robot)) (``learner="paper"``), or the default projected learner,
which first projects the demonstration onto the trajectory model and keeps a step only if the new
plan is closer to what was shown. ``PARTS`` says which reward a demonstration teaches. ``Belief``
keeps posterior samples of the path and velocity weights instead, asks the comparison ``Question``
that tells it most and says what it is unsure of; ``rank_scenes`` says which scene to teach next.
A ``Push`` on the hand while the arm moves is read by ``learn_from_push`` as PHI's smooth
deformation of the rest of the plan: across the motion it bends the path, along it it changes the
speed there, each part learned on its own.
"""

from planner.learning.belief import Belief
from planner.learning.incremental import DEFAULT_LEARNER, LEARNERS, check_learner, learn, weight_change
from planner.learning.next_scene import SceneRegret, expected_regret, rank_scenes
from planner.learning.preprocess import validate_demonstration
from planner.learning.pushes import PUSH_LEARNERS, Push, PushLesson, deformation_shape, learn_from_push
from planner.learning.questions import QUESTION_PARTS, STRATEGIES, Question
from planner.learning.update_rules import PARTS, coactive_update

__all__ = [
    "Belief",
    "Question",
    "SceneRegret",
    "Push",
    "PushLesson",
    "PUSH_LEARNERS",
    "QUESTION_PARTS",
    "STRATEGIES",
    "DEFAULT_LEARNER",
    "LEARNERS",
    "PARTS",
    "check_learner",
    "coactive_update",
    "deformation_shape",
    "expected_regret",
    "learn_from_push",
    "learn",
    "rank_scenes",
    "validate_demonstration",
    "weight_change",
]
