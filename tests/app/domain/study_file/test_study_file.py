"""The study file's format: the shipped JSON Schema is the one the structures generate, the docs'
reference names every key, within-subject orders are balanced, and the files are found."""

from __future__ import annotations

import itertools
import json
import re
from pathlib import Path

import pytest

from app.domain.exceptions import StudyFileError
from app.domain.study_file import json_schema, parse_study, participant_conditions, studies_dir

ROOT = Path(__file__).resolve().parents[4]


def _keys(schema: dict) -> set[str]:
    """Every property name anywhere in the schema (the keys a study file may use)."""
    found: set[str] = set()
    for definition in [schema, *schema.get("$defs", {}).values()]:
        found |= set(definition.get("properties", {}))
    return found


def test_the_committed_schema_is_the_one_the_structures_generate() -> None:
    # regenerate with: python -m app.domain.study_file.schema > studies/study.schema.json
    assert (ROOT / "studies" / "study.schema.json").read_text(encoding="utf-8") == json_schema()


def test_the_reference_page_names_every_key_of_the_schema() -> None:
    page = (ROOT / "docs" / "study-file.md").read_text(encoding="utf-8")
    documented = set(re.findall(r"`([a-z_]+)`", page))
    keys = _keys(json.loads(json_schema()))
    assert len(keys) > 30
    assert keys - documented == set()


def _within(n: int) -> str:
    conditions = "".join(f"[conditions.c{i}]\n" for i in range(n))
    return (
        'title = "t"\nparts = [{kind = "sus", id = "sus-{condition}"}]\n[scenes]\na = { builtin = "scenario-1" }\n'
        f'[design]\nkind = "within"\n{conditions}'
    )


def test_three_conditions_over_six_ids_meet_every_order_once() -> None:
    study = parse_study(_within(3), "three.toml")
    orders = [participant_conditions(study, n) for n in range(6)]
    assert sorted(orders) == sorted(itertools.permutations(("c0", "c1", "c2")))


@pytest.mark.parametrize("k", [2, 4, 5])
def test_every_condition_comes_first_and_precedes_every_other_equally_often(k: int) -> None:
    study = parse_study(_within(k), "k.toml")
    rows = 2 * k if k % 2 else k
    orders = [participant_conditions(study, n) for n in range(rows)]
    firsts = [order[0] for order in orders]
    assert all(firsts.count(f"c{i}") == rows // k for i in range(k))
    pairs = [(a, b) for order in orders for a, b in itertools.pairwise(order)]
    assert len(set(pairs)) == k * (k - 1) and all(pairs.count(p) == pairs.count(pairs[0]) for p in pairs)


def test_a_between_design_balances_the_roster() -> None:
    study = parse_study(_within(3).replace('kind = "within"', 'kind = "between"'), "between.toml")
    assert [participant_conditions(study, n) for n in range(6)] == [("c0",), ("c1",), ("c2",)] * 2


def test_the_study_files_are_found_in_a_checkout_and_missing_ones_say_so(tmp_path) -> None:
    assert studies_dir() == ROOT / "studies"
    assert studies_dir((tmp_path, ROOT / "studies")) == ROOT / "studies"
    with pytest.raises(StudyFileError, match="reinstall prefteach"):
        studies_dir((tmp_path,))
