"""A simulated participant in free play: one demonstration, then ``n`` comparison questions answered.

The participant demonstrates the path once in the scene free play opens on and lets the robot learn
it; then they press "Ask me a question" and answer each question as
:func:`planner.synthetic.answer_comparison` says: by how close each motion comes to their own
preferred motion in that scene (the mean of four of their demonstrations there, path and speed
profile, from their hidden preset), with Boltzmann noise drawn from (seed, question number). Never
from the planner's reward. When the robot has nothing more to ask, the participant stops early.

Example (the answer to a question whose A is the person's own motion; a client is needed only to run):
    >>> from planner import load_scenario
    >>> from planner.synthetic import PRESETS
    >>> ctx = load_scenario("scenario-1")
    >>> person = FreePlayAnswers(None, PRESETS["far-high"], seed=0, run=ParticipantRun("QP01", "far-high"))
    >>> own, other = person.preferred(ctx), PRESETS["close-low"].demonstrate(ctx, np.random.default_rng(0))
    >>> person.answer_for(ctx, {"a": own.to_dict(), "b": other.to_dict()}, 1, own)
    'a'
"""

from __future__ import annotations

from typing import Any

import numpy as np

from app.client.exceptions import ActionRefusedError
from app.client.headless import HeadlessClient
from app.client.pilot_run import ParticipantRun, timed
from planner import Context, Trajectory
from planner.synthetic import Demonstrator, answer_comparison, mean_demonstration

TRUTH_DEMONSTRATIONS = 4  # demonstrations averaged into the person's preferred motion, as the bench does


class FreePlayAnswers:
    """Drives one free-play client: demonstrate, learn, then answer questions (module doc).

    ``seed`` fixes the demonstration, the preferred motion and every answer's noise, so a run can be
    checked answer by answer: :meth:`answer_for` gives the answer to the ``k``-th question, given
    :meth:`preferred`.
    """

    def __init__(self, client: HeadlessClient, person: Demonstrator, seed: int, run: ParticipantRun) -> None:
        self.client, self.person, self.seed, self.run = client, person, seed, run

    def run_questions(self, n: int) -> None:
        """Demonstrate once, then answer up to ``n`` questions (fewer if the robot has nothing to ask)."""
        context = Context.from_dict(self.client.state()["context"])
        demo = self.person.demonstrate(context, np.random.default_rng([self.seed, 1]))
        timed(self.run, "demonstrate", self.client.demonstrate, demo, "path")
        timed(self.run, "learn", self.client.learn, "path")
        self.run.demos.append("path")
        preferred = self.preferred(context)
        for k in range(1, n + 1):
            try:
                question = timed(self.run, "ask", self.client.ask)
            except ActionRefusedError:
                return  # nothing more to ask in this scene
            answer = self.answer_for(context, question, k, preferred)
            timed(self.run, "answer", self.client.compare, answer)
            self.run.answers.append(
                {
                    "question_id": question["id"],
                    "part": question["part"],
                    "information_gain": question["information_gain"],
                    "answer": answer,
                }
            )

    def answer_for(self, context: Context, question: dict[str, Any], k: int, preferred: Trajectory) -> str:
        """This person's answer to the ``k``-th ``question`` (a page question document) in ``context``."""
        a, b = (Trajectory.from_dict(question[key]) for key in ("a", "b"))
        return answer_comparison(context, a, b, preferred, np.random.default_rng([self.seed, 2, k]))

    def preferred(self, context: Context) -> Trajectory:
        """The person's own motion in ``context``: the mean of their ground-truth demonstrations there."""
        rng = np.random.default_rng([self.seed, 3])
        return mean_demonstration(self.person.ground_truth(context, TRUTH_DEMONSTRATIONS, rng))
