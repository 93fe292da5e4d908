"""How the client turns a trajectory into gizmo updates: browser-paced, every given sample on time."""

from __future__ import annotations

import numpy as np
import pytest

from app.client.gizmo import continuous, paced

PERIOD = 0.05  # the browser's 20 Hz


def test_sparse_samples_become_a_continuous_drag_through_each_sample():
    t = np.array([0.0, 1.0, 2.5])
    x = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.5, 0.0]])
    tt, xx = continuous(t, x, PERIOD)
    assert np.diff(tt).max() <= PERIOD + 1e-12
    for ti, xi in zip(t, x, strict=True):
        (k,) = np.flatnonzero(np.isclose(tt, ti))
        assert xx[k] == pytest.approx(xi)
    assert paced(tt, PERIOD) == list(range(len(tt)))  # nothing more to drop


def test_dense_samples_are_throttled_like_a_browser_keeping_first_and_last():
    t = np.linspace(0.0, 1.0, 1001)  # 1 kHz
    keep = paced(t, PERIOD)
    assert keep[0] == 0 and keep[-1] == 1000
    gaps = np.diff(t[keep])
    assert gaps[:-1].min() >= PERIOD - 1e-9 and len(keep) == 21
