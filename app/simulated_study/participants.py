"""Simulated participants: each a person with their own preferences and demonstration habits.

A participant demonstrates through :class:`planner.synthetic.demonstrators.Demonstrator` — via-point splines
with a human-like speed profile, NOT the planner's own trajectory model — so the study measures
generalisation, not self-consistency. Everything a participant does is drawn from a generator
seeded by ``(study seed, participant index)``: the same seed replays the same study.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from app.domain.protocol import training_scenario
from app.simulated_study.exceptions import StudyConfigError
from planner.synthetic import Demonstrator

# Experiment 1's free speed styles (m/s, near the obstacle / elsewhere). Most of the paper's
# participants chose a constant medium speed; slower and faster near it each appeared too.
SPEED_STYLES: dict[str, tuple[float, float]] = {
    "constant": (0.15, 0.15),
    "slow-near": (0.07, 0.22),
    "fast-near": (0.25, 0.12),
}
SPEED_STYLE_ODDS = (0.5, 0.25, 0.25)

# Experiment 2's predefined preferences ("close side", "far from the obstacle", "high above the
# table"), interpreted personally: heights and clearances drawn above the thresholds the dummies
# use (planner.reward.dummies: high ≥ 0.25 m, far ≥ 0.10 m) so every interpretation meets all three.
PREDEFINED_HEIGHT_M = (0.28, 0.40)
PREDEFINED_CLEARANCE_M = (0.11, 0.18)
# Experiment 1's free choices.
FREE_HEIGHT_M = (0.08, 0.36)
FREE_CLEARANCE_M = (0.04, 0.16)
NOISE_M = (0.001, 0.004)  # hand tremor and tracking noise of the demonstrations


@dataclass(frozen=True)
class SimulatedParticipant:
    """One simulated person.

    ``free``: their own preferences for experiment 1 (any side, height, clearance, speed style);
    ``predefined``: their interpretation of experiment 2's preset preferences;
    ``training_scenario``: where experiment 2 trains; ``seed``: the seed of all their randomness.

    Example:
        >>> p = make_participants(2, seed=7)[1]
        >>> p.id, p.training_scenario, p.predefined.side
        ('P02', 'scenario-3', 'close')
    """

    id: str
    index: int
    seed: int
    speed_style: str
    free: Demonstrator
    predefined: Demonstrator
    training_scenario: str

    def rng(self, stream: str) -> np.random.Generator:
        """An independent generator per use (``"exp1"``, ``"exp2"``), stable across runs."""
        return np.random.default_rng([self.seed, self.index, sum(map(ord, stream))])

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready description (for the report's participant table)."""
        return {
            "id": self.id,
            "speed_style": self.speed_style,
            "training_scenario": self.training_scenario,
            "free": asdict(self.free),
            "predefined": asdict(self.predefined),
        }


def make_participants(n: int, seed: int) -> list[SimulatedParticipant]:
    """``n`` participants with preferences drawn from ``seed`` (n ≥ 2: both training halves)."""
    if isinstance(n, bool) or not isinstance(n, int) or n < 2:
        raise StudyConfigError("participants", f"needs at least 2 (one per training scenario), got {n!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise StudyConfigError("seed", f"must be a non-negative integer, got {seed!r}")
    out = []
    for i in range(n):
        rng = np.random.default_rng([seed, i])
        style = str(rng.choice(list(SPEED_STYLES), p=SPEED_STYLE_ODDS))
        near, far = SPEED_STYLES[style]
        noise = float(rng.uniform(*NOISE_M))
        free = Demonstrator(
            side=str(rng.choice(["close", "far"])),
            height_m=float(rng.uniform(*FREE_HEIGHT_M)),
            clearance_m=float(rng.uniform(*FREE_CLEARANCE_M)),
            speed_near=near,
            speed_far=far,
            noise_m=noise,
        )
        predefined = Demonstrator(
            side="close",
            height_m=float(rng.uniform(*PREDEFINED_HEIGHT_M)),
            clearance_m=float(rng.uniform(*PREDEFINED_CLEARANCE_M)),
            speed_near=0.15,
            speed_far=0.15,
            noise_m=noise,
        )
        out.append(SimulatedParticipant(f"P{i + 1:02d}", i, seed, style, free, predefined, training_scenario(i)))
    return out
