"""Camera coverage: which cells the camera has actually seen (in its view, in range, not occluded).

Rays fan out across the horizontal field of view from the camera's position; along each
ray, cells are seen from ``min_range`` (the nearest floor the camera's lower edge shows) up to
``max_range`` or until the first occupied cell of the grid (that cell is seen too: its face was
in view). Floor nearer than ``min_range`` is not seen: a tile there would go unnoticed. The rays' walk is a
compiled kernel where numba is installed (common/compiled.py), the same cells as the numpy code.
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

from minitask5.common.compiled import COMPILED, compile_loops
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
    if COMPILED:
        t = np.arange(step, max_range + 1e-9, step)
        seen = np.zeros(occupied.size, dtype=np.bool_)
        vouched = np.zeros(occupied.size if check is not None else 1, dtype=np.bool_)
        near = np.array(np.broadcast_to(np.asarray(min_range, dtype=float), np.shape(angles)))  # a writable copy
        _walk_rays(occupied.ravel(), where.ravel(), geometry.height, geometry.width, geometry.origin_x,
                   geometry.origin_y, geometry.resolution, float(x), float(y), np.cos(angles), np.sin(angles), t,
                   near, check is not None,
                   check.max_range if check is not None else 0.0,
                   np.asarray(check.margin(t), dtype=float) * np.ones_like(t) if check is not None else t,
                   seen, vouched)
        return np.flatnonzero(seen), (np.flatnonzero(vouched) if check is not None else np.zeros(0, dtype=np.int64))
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
    if COMPILED:
        t = np.arange(step, max_range + 1e-9, step)
        near = np.array(np.broadcast_to(np.asarray(min_range, dtype=float), (angles.shape[1],)))  # a writable copy
        counts = np.zeros(angles.shape[0], dtype=np.int64)
        _count_rays(occupied.ravel(), where.ravel(), geometry.height, geometry.width, geometry.origin_x,
                    geometry.origin_y, geometry.resolution, np.asarray(xs, dtype=float), np.asarray(ys, dtype=float),
                    np.cos(angles), np.sin(angles), t, near, counts)
        return counts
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


@compile_loops
def _cell_at(height: int, width: int, origin_x: float, origin_y: float, resolution: float, x: float, y: float,
             cos: float, sin: float, t: float) -> int:
    """Flat index of the cell under (``x`` + ``cos`` t, ``y`` + ``sin`` t) m (as :func:`_ray_samples` rounds it),
    or -1 outside the grid."""
    col = np.floor((x + cos * t - origin_x) / resolution)
    row = np.floor((y + sin * t - origin_y) / resolution)
    if 0 <= row < height and 0 <= col < width:
        return int(row) * width + int(col)
    return -1


@compile_loops
def _first_blocked(occupied: np.ndarray, height: int, width: int, origin_x: float, origin_y: float,
                   resolution: float, x: float, y: float, cos: float, sin: float, t: np.ndarray) -> int:
    """Index of the first sample along a ray (``x`` + ``cos`` t, ``y`` + ``sin`` t) m in an ``occupied`` cell
    inside the grid, or t's size."""
    for s in range(t.shape[0]):
        cell = _cell_at(height, width, origin_x, origin_y, resolution, x, y, cos, sin, t[s])
        if cell >= 0 and occupied[cell]:
            return s
    return t.shape[0]


@compile_loops
def _walk_rays(occupied: np.ndarray, where: np.ndarray, height: int, width: int, origin_x: float, origin_y: float,
               resolution: float, x: float, y: float, cos: np.ndarray, sin: np.ndarray, t: np.ndarray,
               near: np.ndarray, checking: bool, check_range: float, margins: np.ndarray, seen: np.ndarray,
               vouched: np.ndarray) -> None:
    """:func:`sight_and_check`'s samples as a kernel: mark in ``seen`` (H * W,) the cells :func:`_ray_samples`
    reaches along each ray r (``cos[r]``, ``sin[r]``), and with ``checking`` in ``vouched`` those short of the
    ray's first occupied sample's face by ``margins[s]`` m and within ``check_range`` m."""
    for r in range(cos.shape[0]):
        first = _first_blocked(occupied, height, width, origin_x, origin_y, resolution, x, y, cos[r], sin[r], t)
        face = t[first] - 0.5 * resolution if first < t.shape[0] else np.inf
        for s in range(min(first + 1, t.shape[0])):
            if not t[s] >= near[r]:
                continue
            cell = _cell_at(height, width, origin_x, origin_y, resolution, x, y, cos[r], sin[r], t[s])
            if cell < 0 or not where[cell]:
                continue
            seen[cell] = True
            if checking and t[s] <= check_range and t[s] < face - margins[s]:
                vouched[cell] = True


@compile_loops
def _count_rays(occupied: np.ndarray, where: np.ndarray, height: int, width: int, origin_x: float,
                origin_y: float, resolution: float, xs: np.ndarray, ys: np.ndarray, cos: np.ndarray, sin: np.ndarray,
                t: np.ndarray, near: np.ndarray, counts: np.ndarray) -> None:
    """:func:`counts_in_sight` as a kernel: ``counts[k]``, the distinct cells the rays (``cos[k, r]``,
    ``sin[k, r]``) from (``xs[k]``, ``ys[k]``) m reach, as :func:`_walk_rays` marks them."""
    stamp = np.full(height * width, -1, dtype=np.int64)  # the last place that counted each cell
    for k in range(xs.shape[0]):
        x, y = xs[k], ys[k]
        for r in range(cos.shape[1]):
            first = _first_blocked(occupied, height, width, origin_x, origin_y, resolution, x, y, cos[k, r],
                                   sin[k, r], t)
            for s in range(min(first + 1, t.shape[0])):
                if not t[s] >= near[r]:
                    continue
                cell = _cell_at(height, width, origin_x, origin_y, resolution, x, y, cos[k, r], sin[k, r], t[s])
                if cell >= 0 and where[cell] and stamp[cell] != k:
                    stamp[cell] = k
                    counts[k] += 1


def warm_up() -> None:
    """Compile (or load from numba's cache) the rays' kernels now rather than at the first image."""
    if COMPILED:
        occupied = np.zeros((2, 2), dtype=bool)
        check = FloorCheck(1.0, lambda d: 0.1 * d)
        sight_and_check(occupied, GridGeometry(0.05, 0.0, 0.0, 2, 2), 0.0, 0.0, np.zeros(2), 0.1, 0.05,
                        ~occupied, np.zeros(2), check)
        sight_and_check(occupied, GridGeometry(0.05, 0.0, 0.0, 2, 2), 0.0, 0.0, np.zeros(2), 0.1, 0.05, ~occupied)
        counts_in_sight(occupied, GridGeometry(0.05, 0.0, 0.0, 2, 2), np.zeros(1), np.zeros(1), np.zeros((1, 2)),
                        0.1, 0.05, ~occupied)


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
