"""What the session's mixins (questions, pushes) use of :class:`app.domain.session.TeachingSession`.

Example:
    >>> from app.domain.session import TeachingSession
    >>> issubclass(TeachingSession, SessionParts)
    True
"""

from __future__ import annotations

import threading
from typing import TYPE_CHECKING, Any

from app.domain import records
from app.domain.snapshot import ParticipantRecord
from app.domain.store import Store


class SessionParts:
    """The session's participant, store and lock, and its read and commit (provided by the session)."""

    participant: str
    _store: Store
    _lock: threading.RLock
    _revision_after_push: int | None  # set by a push's commit: the execution it interrupted commits after it

    if TYPE_CHECKING:  # provided by the session

        def _participant(self) -> ParticipantRecord: ...

        def set_scenario(self, name_or_context: Any) -> dict[str, Any]: ...

        def _commit(
            self, p: ParticipantRecord, work: records.Work | dict[str, Any], event: tuple[str, dict[str, Any]]
        ) -> Any: ...
