"""Suite-wide test lanes: a test that needs an expensive shared fixture is ``slow`` wherever it lives."""

from __future__ import annotations

import pytest

# fixtures that take a minute or more to compute once per session on 2 cores
SLOW_FIXTURES = frozenset({"projected_corrections"})


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    for item in items:
        if SLOW_FIXTURES.intersection(getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.slow)
