"""Scene editing: gizmos on start, goal and obstacle; the plan follows live while one is dragged.

Drag updates arrive at ≈ 20 Hz; planning takes tens of ms. A preview thread always plans for the
*latest* dragged scene and drops the ones it could not get to, so the preview keeps up (≥ 10 Hz)
instead of falling behind. On release the edited context is committed once.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable

import numpy as np
import viser

from app.domain.validation import check_scene
from planner import Context

log = logging.getLogger(__name__)

GIZMO_SCALE = 0.1
EDITED_SUFFIX = "-edited"  # an edited scenario is stored as e.g. "scenario-1-edited"
_FIELDS = {"start": "start", "goal": "goal", "obstacle": "obstacle_center"}


def moved(context: Context, which: str, position: np.ndarray) -> Context:
    """``context`` with ``which`` ("start", "goal" or "obstacle") moved to ``position``.

    Raises a ``ValueError`` (:class:`planner.InvalidContextError`, or
    :class:`app.domain.exceptions.InvalidSessionInputError` for a point far off the table) when the
    result is impossible: the caller keeps the last valid scene.
    """
    name = context.name or "scene"
    edited = name if name.endswith(EDITED_SUFFIX) else name + EDITED_SUFFIX  # the data must not claim a study scenario
    return check_scene(context.replace(**{_FIELDS[which]: np.asarray(position, dtype=float)}, name=edited))


class SceneEditor:
    """Three transform gizmos under ``/edit`` that move the task's start, goal and obstacle.

    ``preview(context)`` runs on the editor's own thread for the latest valid dragged scene;
    ``commit(context)`` is called once when a drag ends on a valid scene; ``refuse(why)`` when it
    ends on an impossible one (the gizmos go back to the last valid scene).

    Example:
        >>> from planner import load_scenario
        >>> editor = SceneEditor(client.scene, preview=print, commit=print)
        >>> editor.enable(True, load_scenario("scenario-1"))
        'Drag the gizmos to move start, goal and obstacle.'
        >>> sorted(editor._gizmos)
        ['goal', 'obstacle', 'start']
        >>> editor.enable(False, load_scenario("scenario-1"))
        'Scene editing off.'
        >>> editor.stop()
    """

    def __init__(
        self,
        scene: viser.SceneApi,
        preview: Callable[[Context], None],
        commit: Callable[[Context], None],
        refuse: Callable[[str], None] = print,
    ) -> None:
        self.scene = scene
        self._refuse = refuse  # a release on an impossible scene: the reason, in one line
        self._preview = preview
        self._commit = commit
        self._context: Context | None = None
        self._latest: Context | None = None
        self._wake = threading.Condition()
        self._gizmos: dict[str, viser.TransformControlsHandle] = {}
        self._thread = threading.Thread(target=self._run, name="prefteach-preview", daemon=True)
        self._stopped = False
        self._thread.start()

    def enable(self, on: bool, context: Context) -> str:
        """Show (``on``) or remove the three gizmos at the context's current points."""
        self._context = context
        for gizmo in self._gizmos.values():
            gizmo.remove()
        self._gizmos.clear()
        if on:
            for which, field in _FIELDS.items():
                gizmo = self.scene.add_transform_controls(
                    f"/edit/{which}",
                    scale=GIZMO_SCALE,
                    disable_rotations=True,
                    position=tuple(getattr(context, field)),
                    depth_test=False,
                )
                gizmo.on_update(self._handler(which))
                self._gizmos[which] = gizmo
        return "Drag the gizmos to move start, goal and obstacle." if on else "Scene editing off."

    def place(self, context: Context) -> None:
        """Follow a scene changed elsewhere (scenario picker, reload)."""
        self._context = context
        for which, gizmo in self._gizmos.items():
            gizmo.position = tuple(getattr(context, _FIELDS[which]))

    def stop(self) -> None:
        with self._wake:
            self._stopped = True
            self._wake.notify()

    def _handler(self, which: str) -> Callable:
        async def on_update(event: viser.TransformControlsEvent) -> None:
            if self._context is None:
                return
            try:
                candidate = moved(self._context, which, np.asarray(event.target.position))
            except ValueError as exc:  # an impossible scene mid-drag: keep previewing the last valid one
                if event.phase == "end":  # released there: back to the last valid scene, and say why
                    self.place(self._context)
                    self._refuse(str(exc))
                return
            with self._wake:
                self._latest = candidate
                self._wake.notify()
            if event.phase == "end":
                self._context = candidate
                self._commit(candidate)

        return on_update

    def _run(self) -> None:
        while True:
            with self._wake:
                while self._latest is None and not self._stopped:
                    self._wake.wait()
                if self._stopped:
                    return
                context, self._latest = self._latest, None
            if context is None:  # woken with nothing new (the wait ends only on news or stop)
                continue
            try:
                self._preview(context)
            except Exception:  # noqa: BLE001 - an unplannable preview scene is skipped, not fatal
                log.exception("the edited scene's preview plan failed")
