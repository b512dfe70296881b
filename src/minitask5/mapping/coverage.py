"""Camera coverage: which cells the camera has actually seen (in its view, in range, not occluded).

Rays fan out across the horizontal field of view from the camera's position; along each
ray, cells are seen from ``min_range`` (the nearest floor the camera's lower edge shows) up to
``max_range`` or until the first occupied cell of the grid (that cell is seen too: its face was
in view). Floor nearer than ``min_range`` is not seen: a tile there would go unnoticed.
Unknown cells do not block the view but are not marked either: the camera cannot vouch for
what the grid has not mapped. Searched space means seen by the camera, not only mapped by
the laser.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from minitask5.common.gridgeom import GridGeometry


@dataclass(frozen=True)
class CoverageConfig:
    max_range: float = 2.5  # m within which the camera is trusted to spot an object
    hfov: float = 1.085  # rad
    rays: int = 64


def cells_in_sight(occupied: np.ndarray, geometry: GridGeometry, x: float, y: float, angles: np.ndarray,
                   max_range: float, step: float, where: np.ndarray, min_range=0.0) -> np.ndarray:
    """Flat indices of the ``where`` cells (bool grid) that rays from (x, y) (m, map) along ``angles`` (rad)
    reach between ``min_range`` (m; one for all rays or one per ray) and ``max_range`` (m), sampled every
    ``step`` (m); a ray stops after its first occupied cell (nearer than ``min_range`` too)."""
    t = np.arange(step, max_range + 1e-9, step)
    px = x + np.cos(angles)[:, None] * t[None, :]
    py = y + np.sin(angles)[:, None] * t[None, :]
    cols = np.floor((px - geometry.origin_x) / geometry.resolution).astype(np.int64)
    rows = np.floor((py - geometry.origin_y) / geometry.resolution).astype(np.int64)
    inside = (rows >= 0) & (rows < geometry.height) & (cols >= 0) & (cols < geometry.width)
    r, c = np.where(inside, rows, 0), np.where(inside, cols, 0)
    blocked = occupied[r, c] & inside
    # everything after the first occupied sample of a ray is hidden
    hidden = np.cumsum(blocked, axis=1) - blocked > 0
    near = np.broadcast_to(np.asarray(min_range, dtype=float), angles.shape)[:, None]
    reached = inside & ~hidden & where[r, c] & (t[None, :] >= near)
    return np.unique(r[reached] * geometry.width + c[reached])


def seen_cells(occupied: np.ndarray, known: np.ndarray, geometry: GridGeometry, camera: tuple,
               config: CoverageConfig = CoverageConfig(), min_range: float = 0.0) -> np.ndarray:
    """Flat indices of the cells seen from ``camera`` (x, y, yaw in map) given the grid's masks, from the
    floor at ``min_range`` (m ahead along the optical axis: the image's bottom edge) on."""
    x, y, yaw = camera
    offsets = np.linspace(-config.hfov / 2, config.hfov / 2, config.rays)
    return cells_in_sight(occupied, geometry, x, y, yaw + offsets, config.max_range, geometry.resolution * 0.5,
                          known, min_range / np.cos(offsets))


class CoverageLayer:
    """A boolean layer of seen cells on a grid that may grow (re-laid by :meth:`regrid`)."""

    def __init__(self, geometry: GridGeometry, config: CoverageConfig = CoverageConfig()):
        self.geometry = geometry
        self.config = config
        self.seen = np.zeros(geometry.shape, dtype=bool)

    def regrid(self, geometry: GridGeometry) -> None:
        """Move onto a grown grid of the same resolution."""
        if geometry.same_as(self.geometry):
            return
        grown = np.zeros(geometry.shape, dtype=bool)
        col0 = int(round((self.geometry.origin_x - geometry.origin_x) / geometry.resolution))
        row0 = int(round((self.geometry.origin_y - geometry.origin_y) / geometry.resolution))
        grown[row0:row0 + self.geometry.height, col0:col0 + self.geometry.width] = self.seen
        self.seen, self.geometry = grown, geometry

    def update(self, occupied: np.ndarray, known: np.ndarray, camera: tuple, min_range: float = 0.0) -> int:
        """Mark what the camera at ``camera`` (x, y, yaw) sees from ``min_range`` (m) on; returns how many
        cells were new."""
        index = seen_cells(occupied, known, self.geometry, camera, self.config, min_range)
        new = int(np.count_nonzero(~self.seen.flat[index]))
        self.seen.flat[index] = True
        return new

    def fraction_of(self, region: np.ndarray) -> float:
        """Share (0..1) of the cells of ``region`` (bool mask) that have been seen; 0 for an empty region."""
        total = int(np.count_nonzero(region))
        return float(np.count_nonzero(self.seen & region)) / total if total else 0.0  # nothing mapped, nothing seen
