"""The search region: where a middle waypoint may go, a box (table-relative z) ∩ a reach ball.

Every optimiser stage (screen, lattices, compass refinement, exact local solves) and the learners'
projection search the same region, so it lives below all of them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planner.arrays import BoolArray, FloatArray
from planner.model.arm import SHOULDER_Z


@dataclass(frozen=True)
class SearchRegion:
    """Where a middle waypoint may go: a box (table-relative z) ∩ a reach ball (metres).

    Default = the contract the benchmark uses: x ∈ [0.2, 0.8], y ∈ [−0.7, 0.7],
    z ∈ [table + 0.02, 0.7], within 0.8 m of the shoulder at (0, 0, 0.333) in the base frame.

    Example:
        >>> lo, hi = SearchRegion().bounds(0.0)
        >>> lo.tolist(), hi.tolist()
        ([0.2, -0.7, 0.02], [0.8, 0.7, 0.7])
    """

    x: tuple[float, float] = (0.2, 0.8)
    y: tuple[float, float] = (-0.7, 0.7)
    z_above_table: float = 0.02
    z_max: float = 0.7
    shoulder: tuple[float, float, float] = (0.0, 0.0, SHOULDER_Z)
    reach: float = 0.8

    def bounds(self, table_height: float) -> tuple[FloatArray, FloatArray]:
        """(lower, upper) corners of the box (m) for a table at ``table_height``."""
        lo = np.array([self.x[0], self.y[0], table_height + self.z_above_table])
        hi = np.array([self.x[1], self.y[1], self.z_max])
        return lo, hi

    def contains(self, points: FloatArray, table_height: float, robot_base: FloatArray) -> BoolArray:
        """Boolean mask of the K×3 points inside the region (base-relative ball)."""
        lo, hi = self.bounds(table_height)
        inside = np.all((points >= lo - 1e-9) & (points <= hi + 1e-9), axis=-1)
        in_reach = np.linalg.norm(points - (robot_base + self.shoulder), axis=-1) <= self.reach + 1e-9
        mask: BoolArray = inside & in_reach
        return mask

    def lattice(self, table_height: float, robot_base: FloatArray, spacing: float) -> tuple[FloatArray, BoolArray]:
        """The box's regular lattice at roughly ``spacing`` metres (A×B×C×3) and which points are inside."""
        lo, hi = self.bounds(table_height)
        axes = [np.linspace(a, b, max(2, int(round((b - a) / spacing)) + 1)) for a, b in zip(lo, hi, strict=True)]
        pts = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
        return pts, self.contains(pts, table_height, robot_base)

    def grid(self, table_height: float, robot_base: FloatArray, spacing: float) -> FloatArray:
        """Grid points of the region at roughly ``spacing`` metres (K×3)."""
        pts, inside = self.lattice(table_height, robot_base, spacing)
        inner: FloatArray = pts[inside]
        return inner


DEFAULT_REGION = SearchRegion()
