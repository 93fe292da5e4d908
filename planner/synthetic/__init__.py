"""Synthetic people: demonstrators the tests, the benchmarks and the simulated study teach with.

``PRESETS`` are via-point demonstrators (a preferred side, clearance, height and speeds); ``PEOPLE``
move like people do (submovements with tremor on an irregular sensor clock), so they differ from
the planner's own model family, including preferences the arm cannot fully follow.
``answer_comparison`` is how such a person answers a comparison question: by how close each motion
comes to their own preferred motion, with Boltzmann noise.
"""

from planner.synthetic import demonstrators
from planner.synthetic.answers import BETA_PERSON, SAME_BELOW, SPEED_WEIGHT, answer_comparison, motion_cost
from planner.synthetic.demonstrators import PEOPLE, PRESETS, Demonstrator, HumanDemonstrator, mean_demonstration

__all__ = [
    "BETA_PERSON",
    "PEOPLE",
    "PRESETS",
    "SAME_BELOW",
    "SPEED_WEIGHT",
    "Demonstrator",
    "HumanDemonstrator",
    "answer_comparison",
    "demonstrators",
    "mean_demonstration",
    "motion_cost",
]
