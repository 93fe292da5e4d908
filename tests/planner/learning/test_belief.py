"""planner.Belief: its JSON round trip, refusals, updates, stop rule, confidence and the belief learner."""

import json

import numpy as np
import pytest

from planner import Belief, InvalidBeliefError, InvalidInputError, InvalidQuestionError, Question, learn, load_scenario
from planner.synthetic.demonstrators import PRESETS

CTX = load_scenario("scenario-1")


@pytest.fixture(scope="module")
def taught():
    demo = PRESETS["far-high"].demonstrate(CTX, np.random.default_rng(0))
    return Belief.from_demonstration(CTX, demo, feature_set="paper", seed=3), demo


@pytest.fixture(scope="module")
def question(taught):
    return taught[0].ask(CTX, "path")


def test_a_belief_and_a_question_survive_their_json_round_trip(taught, question):
    belief = taught[0].tell(question, "b")
    doc = json.loads(json.dumps(belief.to_dict()))
    again = Belief.from_dict(doc)
    assert again.to_dict() == belief.to_dict()
    assert np.array_equal(again.weights().path, belief.weights().path)
    q = Question.from_dict(json.loads(json.dumps(question.to_dict())))
    assert q.to_dict() == question.to_dict()
    assert again.tell(q, "a").to_dict() == belief.tell(question, "a").to_dict()  # same evidence, same seed


def test_the_question_has_two_paths_with_one_speed_profile_and_a_gain_in_bits(question):
    assert question.part == "path" and 0.05 <= question.information_gain <= np.log2(3)
    assert not np.allclose(question.a.x, question.b.x)
    # the same speed profile: the robot's own cruise speed on every segment the end ramps leave alone
    from planner.reward.features import segments

    cruise = [np.median(segments(CTX, m)[0]) for m in (question.a, question.b)]
    assert cruise[0] == pytest.approx(cruise[1], rel=0.02)


def test_a_velocity_question_shows_one_path_with_two_speed_profiles(taught):
    q = taught[0].ask(CTX, "velocity")
    assert q.part == "velocity"
    assert np.allclose(q.a.x[[0, -1]], q.b.x[[0, -1]])
    assert q.a.duration != pytest.approx(q.b.duration, rel=1e-3)


def test_an_answer_moves_the_belief_toward_the_motion_chosen(taught, question):
    belief = taught[0]
    from planner.learning.plan_sets import feature_scale
    from planner.learning.questions import part_features

    diff = (part_features(CTX, question.a, "path", "paper") - part_features(CTX, question.b, "path", "paper")) / (
        feature_scale("path", "paper")
    )
    # the same chains (seed) under either answer: "a" leaves them preferring A by more than "b" does
    toward = {answer: float(belief.tell(question, answer).path.samples.mean(axis=0) @ diff) for answer in "ab"}
    assert toward["a"] > toward["b"] + 0.05


def test_past_the_stop_rule_there_is_nothing_to_ask(taught):
    doc = taught[0].to_dict()
    one = doc["path"]["samples"][0]
    doc["path"]["samples"] = [one] * len(doc["path"]["samples"])  # every sample agrees: no answer tells anything
    assert Belief.from_dict(doc).ask(CTX, "path") is None


def test_uncertainty_is_a_confidence_per_preference_and_grows_with_evidence(taught):
    prior, belief = Belief.prior("paper", seed=1).uncertainty(), taught[0].uncertainty()
    assert set(belief) == {"height", "side", "clearance", "speed_near", "speed_far"}
    assert all(0.0 <= v <= 1.0 for v in belief.values())
    assert belief["side"] > prior["side"]


def test_the_belief_learner_plans_with_the_posterior_mean_and_leaves_the_others_as_they_are(taught):
    belief, demo = taught
    from planner import Weights

    want = Belief.from_demonstration(CTX, demo, feature_set="paper").weights()
    got = learn(CTX, demo, Weights("paper"), learner="belief")
    assert np.array_equal(got.path, want.path) and np.array_equal(got.velocity, want.velocity)
    with pytest.raises(InvalidInputError, match="untrained"):
        learn(CTX, demo, belief.weights(), learner="belief")


@pytest.mark.parametrize(
    ("change", "field"),
    [
        (lambda d: d.update(format="other/9"), "format"),
        (lambda d: d.update(seed=-1), "seed"),
        (lambda d: d.update(feature_set="splines"), "feature_set"),
        (lambda d: d.pop("velocity"), "velocity"),
        (lambda d: d["path"].update(samples=[[1.0, 0.0]]), "path.samples"),
        (lambda d: d["path"].update(samples=[[2.0, 0.0, 0.0]]), "path.samples"),
        (lambda d: d["path"]["observations"][0].update(kind="rumour"), "path.observations[0].kind"),
        (lambda d: d["path"]["observations"].append({"kind": "comparison", "chosen": [0, 0, 1]}), "answer"),
        (lambda d: d["velocity"].update(norm=float("nan")), "velocity.norm"),
    ],
)
def test_a_malformed_belief_is_refused_naming_the_field(taught, change, field):
    doc = json.loads(json.dumps(taught[0].to_dict()))
    change(doc)
    with pytest.raises(InvalidBeliefError) as info:
        Belief.from_dict(doc)
    assert field in info.value.field


def test_a_malformed_question_or_answer_is_refused(taught, question):
    doc = question.to_dict()
    with pytest.raises(InvalidQuestionError, match="part"):
        Question.from_dict({**doc, "part": "colour"})
    with pytest.raises(InvalidQuestionError, match="a.t"):
        Question.from_dict({**doc, "a": {"t": [0, 0], "x": [[0, 0, 0], [1, 0, 0]]}})
    with pytest.raises(InvalidQuestionError, match="answer"):
        taught[0].tell(question, "maybe")
    with pytest.raises(InvalidQuestionError, match="feature_set"):
        Belief.prior("rbf").tell(question, "a")
    with pytest.raises(InvalidQuestionError, match="part"):
        taught[0].ask(CTX, "colour")
