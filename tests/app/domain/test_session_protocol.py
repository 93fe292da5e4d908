"""The protocol state machine on its own: step order, allowed actions, counterbalancing."""

from __future__ import annotations

from app.domain import protocol as P


def test_study_follows_the_papers_order():
    ids = [s.id for s in P.STUDY_STEPS]
    assert ids[:3] == ["familiarisation", "e1-scenario-1-path", "e1-scenario-1-velocity"]
    assert ids.index("e1-scenario-3-review") < ids.index("e1-tlx") < ids.index("e2-scenario-1-ground-truth")
    assert ids.index("e2-scenario-3-ground-truth") < ids.index("e2-scenario-1-rate")
    assert ids[-1] == "done" and P.next_step("study", "done").id == "done"


def test_review_step_walks_plan_execute_rate_then_correct_or_continue():
    step = P.find_step("study", "e1-scenario-2-review")
    s = P.statements(step)
    assert P.allowed_actions(step, P.Progress(statements=s)) == ["plan"]
    assert P.allowed_actions(step, P.Progress(has_plan=True, statements=s)) == ["execute"]
    half = P.Progress(has_plan=True, executed=True, rated=frozenset(s[:1]), statements=s)
    assert P.allowed_actions(step, half) == ["execute", "rate"]
    done = P.Progress(has_plan=True, executed=True, rated=frozenset(s), statements=s)
    assert P.allowed_actions(step, done) == ["demonstrate", "execute", "advance"]
    assert P.demo_kinds(step) == ("path",)  # speed is trained once in experiment 1


def test_every_participant_sees_three_different_orders_each_position_once():
    for number in range(12):
        orders = [P.presentation_order(number, s) for s in P.SCENARIOS]
        assert len(set(orders)) == 3
        for position in range(3):
            assert {o[position] for o in orders} == set(P.PRESENTED)


def test_orders_and_training_scenarios_balance_across_participants():
    firsts = [P.presentation_order(n, "scenario-1")[0] for n in range(12)]  # one full cycle
    assert sorted(firsts.count(x) for x in P.PRESENTED) == [4, 4, 4]
    assert [P.training_scenario(n) for n in range(4)] == ["scenario-1", "scenario-3"] * 2
    assert len({P.presentation_order(n, "scenario-2") for n in range(12)}) == 6
