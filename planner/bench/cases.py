"""The benchmark's cases: random scenes planned with weights learned from random simulated people.

A case is a context and the weights to plan it with. :func:`random_cases` draws, from one seed:

- a person (:class:`planner.synthetic.demonstrators.Demonstrator`): side close or far, passing height
  0.03–0.55 m (the top of that range is the edge of the gripper-down reach over a low obstacle),
  clearance 0–0.18 m (below ≈ 4 cm the held object and hand do not allow it: the demonstrator is
  pushed off the obstacle, and the learned weights ask for more than the robot may do), speeds
  0.05–0.35 m/s;
- a training scene (a study scenario or a random scene) and 1–3 coactive learning steps there from
  fresh demonstrations, from untrained weights of either feature set (``paper`` a quarter of the time);
- a random test scene: start and goal at least 0.3 m apart where the arm reaches them gripper-down,
  a sphere of radius 4–15 cm near the straight line between them (so the side matters), resting on
  the table or floating, with the whole gripper and the forearm clear of it at both ends.

:func:`study_cases` are the study's three scenarios with the untrained weights and with the weights
learned in scenario 1 from each preset person (:data:`planner.synthetic.demonstrators.PRESETS`).

Example:
    >>> cases = random_cases(2, seed=0)
    >>> [c.context.name for c in cases], cases[0].weights.feature_set in ("rbf", "paper")
    (['random-0', 'random-1'], True)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planner.exceptions import InvalidContextError
from planner.learning.incremental import DEFAULT_LEARNER, learn
from planner.model.arm import ARM
from planner.model.context import Context, load_scenario, scenario_names
from planner.model.reach import GRIPPER_DOWN_REACH
from planner.model.tool import TOOL
from planner.reward.weights import Weights
from planner.synthetic.demonstrators import PRESETS, Demonstrator, mean_demonstration

_ENDS = ([0.25, -0.6, 0.02], [0.72, 0.6, 0.45])  # m: where starts and goals are drawn (then kept if reachable)


@dataclass(frozen=True)
class BenchCase:
    """One benchmark case: a context and the weights planned with, and who taught them.

    Example:
        >>> case = BenchCase(load_scenario("scenario-1"), Weights(), "untrained")
        >>> case.context.name, case.person
        ('scenario-1', 'untrained')
    """

    context: Context
    weights: Weights
    person: str


def random_scene(rng: np.random.Generator, name: str | None = None) -> Context:
    """A random admissible test scene (module doc), drawn until one is admissible."""
    while True:
        start, goal = rng.uniform(*_ENDS), rng.uniform(*_ENDS)
        if np.linalg.norm(goal - start) < 0.3:
            continue
        radius = rng.uniform(0.04, 0.15)
        side = np.array([start[1] - goal[1], goal[0] - start[0], 0.0])
        centre = start + rng.uniform(0.2, 0.8) * (goal - start)
        centre += rng.uniform(-1.0, 1.0) * (radius + 0.05) * side / max(float(np.linalg.norm(side)), 1e-9)
        centre[2] = rng.uniform(radius, radius + 0.12) if rng.random() < 0.7 else rng.uniform(0.0, 0.35)
        try:
            context = Context(start, goal, centre, radius, name=name)
        except InvalidContextError:
            continue  # an end inside the sphere
        ends = np.stack([start, goal])
        clear = min(
            TOOL.clearance(ends, centre, radius).min(),
            ARM.clearance(ends, centre, radius, context.robot_base).min(),
        )
        if GRIPPER_DOWN_REACH.contains(ends).all() and clear >= 0.01:
            return context


def random_person(rng: np.random.Generator) -> Demonstrator:
    """A random simulated person (module doc)."""
    return Demonstrator(
        side=str(rng.choice(["close", "far"])),
        height_m=float(rng.uniform(0.03, 0.55)),
        clearance_m=float(rng.uniform(0.0, 0.18)),
        speed_near=float(rng.uniform(0.05, 0.3)),
        speed_far=float(rng.uniform(0.05, 0.35)),
        noise_m=float(rng.uniform(0.001, 0.004)),
    )


def random_cases(n: int, seed: int = 0, learner: str = DEFAULT_LEARNER) -> list[BenchCase]:
    """``n`` cases (module doc), weights learned with ``learner``; case i depends on (seed, i) alone,
    so a prefix is a smaller sample."""
    out = []
    for i in range(n):
        rng = np.random.default_rng([seed, i])
        feature_set = "paper" if rng.random() < 0.25 else "rbf"
        person = random_person(rng)
        train = load_scenario(str(rng.choice(scenario_names()))) if rng.random() < 0.5 else random_scene(rng)
        weights = Weights(feature_set)
        for _ in range(int(rng.integers(1, 4))):
            weights = learn(train, person.demonstrate(train, rng), weights, learner=learner)
        label = f"{person.side} h={person.height_m:.2f} q={person.clearance_m:.3f}"
        out.append(BenchCase(random_scene(rng, f"random-{i}"), weights, label))
    return out


def study_cases(seed: int = 0, presets: list[str] | None = None) -> list[BenchCase]:
    """The study scenarios with untrained weights and with each preset's, learned in scenario 1."""
    contexts = [load_scenario(name) for name in scenario_names()]
    rng = np.random.default_rng(seed)
    out = []
    for feature_set in ("rbf", "paper"):
        taught = {"untrained": Weights(feature_set)}
        for name in presets if presets is not None else sorted(PRESETS):
            demo = mean_demonstration(PRESETS[name].ground_truth(contexts[0], 4, rng))
            taught[name] = learn(contexts[0], demo, Weights(feature_set))
        out += [BenchCase(c, w, f"{person} ({feature_set})") for person, w in taught.items() for c in contexts]
    return out
