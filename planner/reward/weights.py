"""The learned human reward weights θ_H = (θ_HP, θ_HV) and their JSON shape."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from planner._validate import as_array, as_float, check_keys
from planner.arrays import FloatArray
from planner.exceptions import InvalidWeightsError
from planner.reward.features import (
    DEFAULT_FEATURE_SET,
    DEFAULT_PARAMS,
    FEATURE_SETS,
    SCALAR_FEATURES,
    path_layout,
    path_size,
    unflatten_path,
)


@dataclass(frozen=True, init=False)
class Weights:
    """θ_HP (one weight per path feature) and θ_HV (2×9: ``near`` and ``far`` speed RBFs).

    R_P = θ_HP·Φ_P and R_V = θ_HV·Φ_V with the normalised counts of :mod:`planner.reward.features`.
    ``Weights()`` is the untrained learner (all zeros: the robot's own objectives alone decide).
    ``feature_set`` is ``"rbf"`` (default: the paper's three path features plus RBFs over height
    and clearance) or ``"paper"`` (exactly the paper's features).

    Example:
        >>> w = Weights.from_dict({"path": {"height": -1, "obstacle_distance": 0, "obstacle_side": 1},
        ...     "velocity": {"near": [0] * 9, "far": [0] * 9}})
        >>> w.feature_set, w.to_dict()["path"]["obstacle_side"]
        ('paper', 1.0)
    """

    feature_set: str
    path: FloatArray
    velocity: FloatArray

    def __init__(
        self, feature_set: str = DEFAULT_FEATURE_SET, path: ArrayLike | None = None, velocity: ArrayLike | None = None
    ) -> None:
        if feature_set not in FEATURE_SETS:
            raise InvalidWeightsError("feature_set", f"unknown {feature_set!r} (known: {', '.join(FEATURE_SETS)})")
        n_path, n_vel = path_size(feature_set), DEFAULT_PARAMS.n_velocity
        theta_p = np.zeros(n_path) if path is None else as_array(path, "path", (n_path,), InvalidWeightsError)
        theta_v = (
            np.zeros((2, n_vel))
            if velocity is None
            else as_array(velocity, "velocity", (2, n_vel), InvalidWeightsError)
        )
        object.__setattr__(self, "feature_set", feature_set)
        for name, value in (("path", theta_p), ("velocity", theta_v)):
            arr = np.array(value, dtype=float)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @classmethod
    def default(cls, feature_set: str = DEFAULT_FEATURE_SET) -> Weights:
        """The untrained weights (zeros) of a feature set."""
        return cls(feature_set=feature_set)

    def replace(self, path: ArrayLike | None = None, velocity: ArrayLike | None = None) -> Weights:
        """A copy with the path and/or velocity part replaced."""
        return Weights(
            self.feature_set, self.path if path is None else path, self.velocity if velocity is None else velocity
        )

    @classmethod
    def from_dict(cls, doc: Any) -> Weights:
        """Parse the JSON shape; the feature set is ``doc["feature_set"]`` or inferred from the path keys.

        Raises :class:`InvalidWeightsError` naming the field for unknown keys, wrong lengths or
        non-numbers.
        """
        check_keys(doc, "", ("path", "velocity"), ("feature_set",), InvalidWeightsError)
        feature_set = doc.get("feature_set")
        path_doc = doc["path"]
        if feature_set is None:
            is_rbf = isinstance(path_doc, dict) and any(k in path_doc for k in ("height_rbf", "clearance_rbf"))
            feature_set = "rbf" if is_rbf else "paper"
        if feature_set not in FEATURE_SETS:
            raise InvalidWeightsError("feature_set", f"unknown {feature_set!r} (known: {', '.join(FEATURE_SETS)})")
        layout = path_layout(feature_set)
        check_keys(path_doc, "path", [name for name, _ in layout], (), InvalidWeightsError)
        blocks: list[FloatArray] = []
        for name, n in layout:
            where = f"path.{name}"
            if name in SCALAR_FEATURES:
                blocks.append(np.array([as_float(path_doc[name], where, InvalidWeightsError)]))
            else:
                blocks.append(as_array(path_doc[name], where, (n,), InvalidWeightsError))
        vel_doc = check_keys(doc["velocity"], "velocity", ("near", "far"), (), InvalidWeightsError)
        n_vel = DEFAULT_PARAMS.n_velocity
        vel = [as_array(vel_doc[k], f"velocity.{k}", (n_vel,), InvalidWeightsError) for k in ("near", "far")]
        return cls(feature_set, np.concatenate(blocks), np.stack(vel))

    def to_dict(self) -> dict[str, Any]:
        """The JSON shape, with ``feature_set`` so a round trip keeps it."""
        return {
            "feature_set": self.feature_set,
            "path": unflatten_path(self.path, self.feature_set),
            "velocity": {"near": self.velocity[0].tolist(), "far": self.velocity[1].tolist()},
        }
