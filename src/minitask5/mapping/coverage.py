"""Camera coverage: which cells the camera has actually seen (in its view, in range, not occluded).

Rays fan out across the horizontal field of view from the camera's position; along each
ray, cells are seen from ``min_range`` (the nearest floor the camera's lower edge shows) up to
``max_range`` or until the first occupied cell of the grid (that cell is seen too: its face was
in view). Floor nearer than ``min_range`` is not seen: a tile there would go unnoticed.
Unknown cells do not block the view but are not marked either: the camera cannot vouch for
what the grid has not mapped. Searched space means seen by the camera, not only mapped by
the laser.

A second layer, ``checked``, holds the floor the tile detector could vouch for (see
perception/tiles.py): within the detector's range, and short of the first occupied cell by the
margin it demands of a floor point before the laser's hit. A strip in front of a wall is seen
(an object there would show) but not checked for tiles; a body turning there is not safe.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional, Tuple

import numpy as np

from minitask5.common.gridgeom import GridGeometry


@dataclass(frozen=True)
class CoverageConfig:
    max_range: float = 2.5  # m within which the camera is trusted to spot an object
    hfov: float = 1.085  # rad
    rays: int = 64


@dataclass(frozen=True)
class FloorCheck:
    """What floor a detector on the camera's image vouches for: within ``max_range`` (m), and nearer than the
    first occupied cell along the ray by ``margin(distance)`` (m, of the distance in m)."""

    max_range: float
    margin: Callable[[np.ndarray], np.ndarray]


def cells_in_sight(occupied: np.ndarray, geometry: GridGeometry, x: float, y: float, angles: np.ndarray,
                   max_range: float, step: float, where: np.ndarray, min_range=0.0) -> np.ndarray:
    """Flat indices of the ``where`` cells (bool grid) that rays from (x, y) (m, map) along ``angles`` (rad)
    reach between ``min_range`` (m; one for all rays or one per ray) and ``max_range`` (m), sampled every
    ``step`` (m); a ray stops after its first occupied cell (nearer than ``min_range`` too)."""
    return sight_and_check(occupied, geometry, x, y, angles, max_range, step, where, min_range)[0]


def sight_and_check(occupied: np.ndarray, geometry: GridGeometry, x: float, y: float, angles: np.ndarray,
                    max_range: float, step: float, where: np.ndarray, min_range=0.0,
                    check: Optional[FloorCheck] = None) -> Tuple[np.ndarray, np.ndarray]:
    """As :func:`cells_in_sight`, and the flat indices of those cells that ``check`` vouches for (none without)."""
    t, flat, blocked, reached = _ray_samples(occupied, geometry, x, y, angles, max_range, step, where, min_range)
    seen = _distinct(flat[reached])
    if check is None:
        return seen, np.zeros(0, dtype=np.int64)
    first_blocked = np.where(blocked.any(axis=1), t[np.argmax(blocked, axis=1)], np.inf)[:, None]
    # the occupied sample lies up to half a cell inside the wall: its face is that much nearer
    face = first_blocked - 0.5 * geometry.resolution
    vouched = reached & (t[None, :] <= check.max_range) & (t[None, :] < face - check.margin(t)[None, :])
    return seen, _distinct(flat[vouched])


def counts_in_sight(occupied: np.ndarray, geometry: GridGeometry, xs: np.ndarray, ys: np.ndarray,
                    angles: np.ndarray, max_range: float, step: float, where: np.ndarray, min_range=0.0) -> np.ndarray:
    """How many cells :func:`cells_in_sight` finds from each of K places at once: (K,) counts for rays from
    (``xs[k]``, ``ys[k]``) m along ``angles[k]`` (K, R) rad (``min_range`` one for all or (R,) per ray)."""
    _, flat, _, reached = _ray_samples(occupied, geometry, np.asarray(xs, dtype=float)[:, None, None],
                                       np.asarray(ys, dtype=float)[:, None, None], angles, max_range, step, where,
                                       min_range)
    place = np.broadcast_to(np.arange(angles.shape[0])[:, None, None], flat.shape)
    keys = np.unique(place[reached] * occupied.size + flat[reached])  # (place, cell) pairs, each once
    return np.bincount(keys // occupied.size, minlength=angles.shape[0])


def _ray_samples(occupied: np.ndarray, geometry: GridGeometry, x, y, angles: np.ndarray, max_range: float,
                 step: float, where: np.ndarray, min_range) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(t, flat, blocked, reached): the sample distances (S,) m every ``step`` m up to ``max_range`` m along rays
    from (``x``, ``y``) m (scalars, or arrays broadcasting against ``angles`` (..., R) rad with a samples axis),
    and per sample (..., R, S) its flat cell (0 outside the grid), whether it is occupied and whether the camera
    reaches it (inside, a ``where`` cell, not behind an occupied one, from ``min_range`` m on)."""
    t = np.arange(step, max_range + 1e-9, step)
    px = x + np.cos(angles)[..., None] * t
    py = y + np.sin(angles)[..., None] * t
    cols = np.floor((px - geometry.origin_x) / geometry.resolution).astype(np.int64)
    rows = np.floor((py - geometry.origin_y) / geometry.resolution).astype(np.int64)
    inside = (rows >= 0) & (rows < geometry.height) & (cols >= 0) & (cols < geometry.width)
    flat = np.where(inside, rows * geometry.width + cols, 0)  # samples outside the grid read cell 0, masked out
    blocked = np.take(occupied, flat) & inside
    # everything after the first occupied sample of a ray is hidden
    hidden = np.cumsum(blocked, axis=-1) - blocked > 0
    near = np.broadcast_to(np.asarray(min_range, dtype=float), angles.shape)[..., None]
    reached = inside & ~hidden & np.take(where, flat) & (t >= near)
    return t, flat, blocked, reached


def _distinct(cells: np.ndarray) -> np.ndarray:
    """np.unique of flat cell indices taken ray by ray (a ray's samples, half a cell apart, repeat cells in runs:
    those are dropped before the sort)."""
    if cells.size > 1:
        cells = cells[np.concatenate([[True], cells[1:] != cells[:-1]])]
    return np.unique(cells)


def seen_cells(occupied: np.ndarray, known: np.ndarray, geometry: GridGeometry, camera: tuple,
               config: CoverageConfig = CoverageConfig(), min_range: float = 0.0,
               check: Optional[FloorCheck] = None) -> Tuple[np.ndarray, np.ndarray]:
    """Flat indices of the cells seen from ``camera`` (x, y, yaw in map) given the grid's masks, from the
    floor at ``min_range`` (m ahead along the optical axis: the image's bottom edge) on; and of those that
    ``check`` vouches for (checked floor is seen floor: within both ranges)."""
    x, y, yaw = camera
    offsets = np.linspace(-config.hfov / 2, config.hfov / 2, config.rays)
    return sight_and_check(occupied, geometry, x, y, yaw + offsets, config.max_range, geometry.resolution * 0.5,
                           known, min_range / np.cos(offsets), check)


class CoverageLayer:
    """A boolean layer of seen cells on a grid that may grow (re-laid by :meth:`regrid`)."""

    def __init__(self, geometry: GridGeometry, config: CoverageConfig = CoverageConfig()):
        self.geometry = geometry
        self.config = config
        self.seen = np.zeros(geometry.shape, dtype=bool)
        self.checked = np.zeros(geometry.shape, dtype=bool)  # seen floor the tile detector vouches for

    def regrid(self, geometry: GridGeometry) -> None:
        """Move onto a grown grid of the same resolution."""
        if geometry.same_as(self.geometry):
            return
        col0 = int(round((self.geometry.origin_x - geometry.origin_x) / geometry.resolution))
        row0 = int(round((self.geometry.origin_y - geometry.origin_y) / geometry.resolution))
        layers = []
        for layer in (self.seen, self.checked):
            grown = np.zeros(geometry.shape, dtype=bool)
            grown[row0:row0 + self.geometry.height, col0:col0 + self.geometry.width] = layer
            layers.append(grown)
        (self.seen, self.checked), self.geometry = layers, geometry

    def update(self, occupied: np.ndarray, known: np.ndarray, camera: tuple, min_range: float = 0.0,
               check: Optional[FloorCheck] = None) -> int:
        """Mark what the camera at ``camera`` (x, y, yaw) sees from ``min_range`` (m) on, and what of it
        ``check`` vouches for (without one: all of it); returns how many cells were newly seen."""
        index, checked = seen_cells(occupied, known, self.geometry, camera, self.config, min_range, check)
        new = int(np.count_nonzero(~self.seen.flat[index]))
        self.seen.flat[index] = True
        self.checked.flat[index if check is None else checked] = True
        return new

    def fraction_of(self, region: np.ndarray) -> float:
        """Share (0..1) of the cells of ``region`` (bool mask) that have been seen; 0 for an empty region."""
        total = int(np.count_nonzero(region))
        return float(np.count_nonzero(self.seen & region)) / total if total else 0.0  # nothing mapped, nothing seen
