"""Goals kept out of the explorer's choice: the ones visited and the ones given up (or waiting for a retry).

One object says what "the same goal" means everywhere a goal is checked against them: a goal within
``tolerance`` (m) of one of the ``points`` (x, y m, in the map frame) is kept out. Frontier search
(mapping/frontiers.py), the target search (explorer/targets.py) and the explore behaviour use it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterator, Tuple

import cv2
import numpy as np

from minitask5.common.gridgeom import GridGeometry

Point = Tuple[float, float]


@dataclass(frozen=True)
class Blacklist:
    """Points (map, m) and the distance (m) within which a goal is one of them."""

    points: Tuple[Point, ...] = ()
    tolerance: float = 0.4

    def __len__(self) -> int:
        return len(self.points)

    def __iter__(self) -> Iterator[Point]:
        return iter(self.points)

    def __contains__(self, xy: object) -> bool:
        """Whether the goal ``xy`` (x, y m) lies within the tolerance of a point."""
        x, y = xy  # type: ignore[misc]
        return any(math.hypot(x - bx, y - by) <= self.tolerance for bx, by in self.points)

    def plus(self, *points: Point) -> "Blacklist":
        """This blacklist with ``points`` added."""
        return Blacklist(self.points + tuple(points), self.tolerance)

    def clear_of(self, xy: np.ndarray) -> np.ndarray:
        """Which of the points ``xy`` (N, 2) m lie farther than the tolerance from every point (bool, N)."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        clear = np.ones(len(xy), dtype=bool)
        for bx, by in self.points:
            clear &= np.hypot(xy[:, 0] - bx, xy[:, 1] - by) > self.tolerance
        return clear

    def mask(self, geometry: GridGeometry, margin_cells: int = 0) -> np.ndarray:
        """Cells of ``geometry`` within the tolerance (plus ``margin_cells``) of a point (bool grid; a disc of
        whole cells, so a margin of a cell makes it cover every cell :meth:`__contains__` would)."""
        near = np.zeros(geometry.shape, dtype=bool)
        radius = int(np.ceil(self.tolerance / geometry.resolution)) + margin_cells
        for bx, by in self.points:
            row, col = geometry.cell_of(bx, by)
            cv2.circle(near.view(np.uint8), (col, row), radius, 1, -1)
        return near
