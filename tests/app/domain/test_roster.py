"""The experimenter's list of participants, IDs made in advance, and the skip of a step."""

from __future__ import annotations

import pytest

from app.domain.exceptions import InvalidSessionInputError, ProtocolError
from app.domain.roster import create_ids, is_known, list_participants, position, skip_step
from app.domain.session import TeachingSession
from app.domain.store import Store


@pytest.fixture()
def db(tmp_path):
    return str(tmp_path / "study.sqlite")


def test_created_ids_number_on_from_the_highest_and_carry_their_training_scenario(db):
    store = Store.open(db)
    try:
        assert create_ids(store, 2) == ["P01", "P02"]
        TeachingSession.open(db, "P07").close()  # someone signed in with a hand-made ID
        assert create_ids(store, 1, training_scenario="scenario-3") == ["P08"]
        assert create_ids(store, 1, prefix="pilot") == ["pilot01"]
        session = TeachingSession.open(db, "P08")  # the first sign-in takes the assigned scenario
        session.close()
        rows = {s.participant: s for s in list_participants(store)}
        assert list(rows) == ["P07", "P08", "P01", "P02", "pilot01"]  # signed in first, then waiting IDs
        assert rows["P08"].training_scenario == "scenario-3" and rows["P08"].started
        assert rows["P07"].training_scenario == "scenario-1"  # the alternation: first study participant
        assert not rows["P01"].started and rows["P01"].last_activity is None and rows["P01"].position is None
        assert rows["P07"].position == (1, 13) and rows["P07"].last_activity is not None
        assert is_known(store, "P02") and is_known(store, "P07") and not is_known(store, "P99")
    finally:
        store.close()


@pytest.mark.parametrize(
    ("count", "prefix", "training", "field"),
    [(0, "P", None, "count"), (101, "P", None, "count"), (1, "9x", None, "prefix"), (1, "P", "scenario-9", "training")],
)
def test_bad_requests_name_their_field_and_create_nothing(db, count, prefix, training, field):
    store = Store.open(db)
    try:
        with pytest.raises(InvalidSessionInputError, match=field):
            create_ids(store, count, prefix=prefix, training_scenario=training)
        assert list_participants(store) == []
    finally:
        store.close()


def test_skipping_moves_a_participant_on_only_where_the_protocol_allows_it(db):
    TeachingSession.open(db, "S01").close()
    assert skip_step(db, "S01")["step"] == "e1-scenario-1-path"  # familiarisation skipped
    with pytest.raises(ProtocolError):
        skip_step(db, "S01")  # a demonstration step ends with its demonstration only
    with pytest.raises(InvalidSessionInputError, match="not signed in"):
        skip_step(db, "S02")


def test_position_counts_the_steps_a_participant_works_through():
    assert position("study", "e2-scenario-3-rate") == (13, 13)
    assert position("study", "done") == (14, 13)
