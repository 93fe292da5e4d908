"""Counterbalancing: which conditions a participant meets, in which order, and in which order an
evaluation block shows its motions. Participants are numbered 0, 1, … in sign-in order.

Within subjects the orders are the rows of a balanced Latin square (Williams 1949): for k
conditions, first row 0, 1, k−1, 2, k−2, …, row i adds i mod k; for odd k the mirrored rows follow,
so every condition precedes every other equally often. With k = 3 those six rows are all six orders.
Between subjects participant n gets condition n mod k, so the roster is balanced.

Example:
    >>> latin_orders(3)
    ((0, 1, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0), (0, 2, 1), (1, 0, 2))
    >>> latin_orders(4)[:2]
    ((0, 1, 3, 2), (1, 2, 0, 3))
"""

from __future__ import annotations

from app.domain.study_file.schema import StudyFile


def latin_orders(k: int) -> tuple[tuple[int, ...], ...]:
    """The rows of a balanced Latin square over 0..k−1 (2k rows for odd k, k for even k)."""
    first = [0]
    for j in range(1, k):
        first.append((j + 1) // 2 if j % 2 else k - j // 2)
    rows = tuple(tuple((c + i) % k for c in first) for i in range(k))
    return rows if k % 2 == 0 or k == 1 else rows + tuple(row[::-1] for row in rows)


def design_conditions(study: StudyFile) -> tuple[str, ...]:
    """The conditions the design assigns (every condition of the file unless the design names some)."""
    if study.design is not None and study.design.conditions is not None:
        return tuple(study.design.conditions)
    return tuple(study.conditions)


def participant_conditions(study: StudyFile, number: int) -> tuple[str, ...]:
    """The conditions participant ``number`` meets, in their order."""
    names = design_conditions(study)
    if study.design is None or study.design.kind == "between":
        return (names[number % len(names)],)
    orders = latin_orders(len(names))
    return tuple(names[i] for i in orders[number % len(orders)])


def presentation_order(motions: tuple[str, ...], number: int, scene_index: int) -> tuple[str, ...]:
    """The order of an evaluation block's ``motions`` for one participant and scene.

    Rows of a cyclic Latin square (entry (i + j) mod K) or of its mirror ((−i − j) mod K), the row
    rotated by participant number so each motion takes each position once over K scenes; the
    square alternates every two participants, crossed with the alternating training scene.

    Example:
        >>> [presentation_order(("a", "b", "c"), n, 0) for n in (0, 1, 2)]
        [('a', 'b', 'c'), ('b', 'c', 'a'), ('b', 'a', 'c')]
    """
    k = len(motions)
    row = (scene_index + number) % k
    sign = 1 if (number // 2) % 2 == 0 else -1
    return tuple(motions[(sign * (row + j)) % k] for j in range(k))


def training_scene(scenes: list[str], number: int) -> str:
    """The scene whose demonstrations train participant ``number``: ``scenes`` in turn by number."""
    return scenes[number % len(scenes)]
