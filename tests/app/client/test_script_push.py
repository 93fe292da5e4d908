"""The script's push step: what it accepts and how it says what is wrong."""

from __future__ import annotations

import pytest

from app.client.exceptions import ScriptError
from app.client.script import parse_script


def test_a_push_step_carries_its_time_length_and_force() -> None:
    (step,) = parse_script([{"push": {"at_s": 2, "duration_s": 0.5, "force_n": [0, 0, 15.0]}}])
    assert step.kind == "push" and step.arg == {"at_s": 2, "duration_s": 0.5, "force_n": [0, 0, 15.0]}


@pytest.mark.parametrize(
    ("arg", "where"),
    [
        ({"at_s": -1, "duration_s": 0.5, "force_n": [0, 0, 1]}, r"steps\[0\]\.push\.at_s"),
        ({"at_s": 1, "duration_s": "long", "force_n": [0, 0, 1]}, r"steps\[0\]\.push\.duration_s"),
        ({"at_s": 1, "duration_s": 0.5, "force_n": [0, 1]}, r"steps\[0\]\.push\.force_n"),
        ({"at_s": 1, "duration_s": 0.5, "force_n": [0, True, 1]}, r"steps\[0\]\.push\.force_n"),
        ({"at_s": 1, "force_n": [0, 0, 1]}, r"steps\[0\]\.push"),
        ([1, 2, 3], r"steps\[0\]\.push"),
    ],
)
def test_a_malformed_push_step_is_refused_naming_the_field(arg: object, where: str) -> None:
    with pytest.raises(ScriptError, match=where):
        parse_script([{"push": arg}])
