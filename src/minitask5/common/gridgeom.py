"""Geometry of a regular 2-D grid in ``map``: cell <-> metres, ray tracing, resampling.

A grid has ``width`` x ``height`` square cells of ``resolution`` m; ``origin`` is the map
position (m) of the outer corner of cell (row 0, col 0); rows grow with y, columns with x,
as in nav_msgs/OccupancyGrid. No ROS imports.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import List, Tuple

import numpy as np

from minitask5.common.compiled import COMPILED, compile_loops


@dataclass(frozen=True)
class GridGeometry:
    """Where a grid lies: cell size (m), corner of cell (0, 0) in map (m), size in cells."""

    resolution: float
    origin_x: float
    origin_y: float
    width: int
    height: int

    @property
    def shape(self) -> Tuple[int, int]:
        return self.height, self.width

    def cells_of(self, xy: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
        """(rows, cols) int arrays of the cells holding points ``xy`` (N, 2) m; may lie outside."""
        pts = np.asarray(xy, dtype=float).reshape(-1, 2)
        cols = np.floor((pts[:, 0] - self.origin_x) / self.resolution).astype(np.int64)
        rows = np.floor((pts[:, 1] - self.origin_y) / self.resolution).astype(np.int64)
        return rows, cols

    def cell_of(self, x: float, y: float) -> Tuple[int, int]:
        rows, cols = self.cells_of(np.array([[x, y]]))
        return int(rows[0]), int(cols[0])

    def inside(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """Which (rows, cols) lie inside the grid."""
        return (rows >= 0) & (rows < self.height) & (cols >= 0) & (cols < self.width)

    def center_of(self, row: int, col: int) -> Tuple[float, float]:
        """Map position (m) of a cell's centre."""
        return (self.origin_x + (col + 0.5) * self.resolution, self.origin_y + (row + 0.5) * self.resolution)

    def centers_of(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """Map positions (N, 2) m of cell centres."""
        return np.stack([self.origin_x + (np.asarray(cols) + 0.5) * self.resolution,
                         self.origin_y + (np.asarray(rows) + 0.5) * self.resolution], axis=1)

    def same_as(self, other: "GridGeometry", tol: float = 1e-6) -> bool:
        return (self.width == other.width and self.height == other.height
                and abs(self.resolution - other.resolution) < tol
                and abs(self.origin_x - other.origin_x) < tol and abs(self.origin_y - other.origin_y) < tol)


def ray_cells(geometry: GridGeometry, origin: np.ndarray, ends: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """Cells crossed by the segments from ``origin`` (2,) to each of ``ends`` (N, 2), end cells excluded.

    Samples every segment at a third of a cell, so no crossed cell is skipped (short of the end cell); returns
    unique (rows, cols) inside the grid, in row-major order. The samples are a compiled kernel where numba is
    installed (common/compiled.py), the same cells.
    """
    ends = np.asarray(ends, dtype=float).reshape(-1, 2)
    if ends.shape[0] == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    lengths = np.linalg.norm(ends - origin, axis=1)
    step = geometry.resolution / 3.0
    samples = int(np.ceil(lengths.max() / step)) + 1
    t = np.arange(samples) * step  # (S,)
    directions = (ends - origin) / np.maximum(lengths, 1e-12)[:, None]
    crossed = np.zeros((geometry.height, geometry.width), dtype=bool)  # a scatter, not a sort, makes them unique
    if COMPILED:
        _mark_crossed(crossed, origin[0], origin[1], directions, t, lengths - step, geometry.origin_x,
                      geometry.origin_y, geometry.resolution)
    else:
        inside_segment = t[None, :] < (lengths[:, None] - step)  # stop short of the end cell
        # cells_of per axis: the (N, S, 2) points array and cells_of's reshaping took 4.8 ms of this function's 0.7
        xs = (origin[0] + directions[:, 0, None] * t[None, :])[inside_segment]
        ys = (origin[1] + directions[:, 1, None] * t[None, :])[inside_segment]
        cols = np.floor((xs - geometry.origin_x) / geometry.resolution).astype(np.int64)
        rows = np.floor((ys - geometry.origin_y) / geometry.resolution).astype(np.int64)
        keep = geometry.inside(rows, cols)
        crossed[rows[keep], cols[keep]] = True
    flat = np.flatnonzero(crossed)
    return flat // geometry.width, flat % geometry.width


def warm_up() -> None:
    """Compile (or load from numba's cache) :func:`ray_cells`' kernel now rather than at the first scan."""
    if COMPILED:
        ray_cells(GridGeometry(0.05, 0.0, 0.0, 2, 2), np.zeros(2), np.ones((1, 2)))


@compile_loops
def _mark_crossed(crossed: np.ndarray, x: float, y: float, directions: np.ndarray, t: np.ndarray,
                  short_of_end: np.ndarray, origin_x: float, origin_y: float, resolution: float) -> None:
    """:func:`ray_cells`'s samples as a kernel: set the cells of ``crossed`` (H, W) bool at (``x``, ``y``) +
    ``directions[n]`` x ``t[s]`` m for every ``t[s]`` below ``short_of_end[n]`` m (cells of ``resolution`` m from
    (``origin_x``, ``origin_y``) m)."""
    height, width = crossed.shape
    for n in range(directions.shape[0]):
        for s in range(t.shape[0]):
            if not t[s] < short_of_end[n]:
                continue
            col = np.floor((x + directions[n, 0] * t[s] - origin_x) / resolution)
            row = np.floor((y + directions[n, 1] * t[s] - origin_y) / resolution)
            if 0 <= row < height and 0 <= col < width:
                crossed[int(row), int(col)] = True


def resample_nearest(data: np.ndarray, source: GridGeometry, target: GridGeometry, fill: int) -> np.ndarray:
    """``data`` laid on ``source`` looked up at every cell centre of ``target`` (nearest cell; ``fill`` outside)."""
    rows = np.arange(target.height)
    cols = np.arange(target.width)
    ys = target.origin_y + (rows + 0.5) * target.resolution
    xs = target.origin_x + (cols + 0.5) * target.resolution
    src_rows = np.floor((ys - source.origin_y) / source.resolution).astype(np.int64)
    src_cols = np.floor((xs - source.origin_x) / source.resolution).astype(np.int64)
    row_ok = (src_rows >= 0) & (src_rows < source.height)
    col_ok = (src_cols >= 0) & (src_cols < source.width)
    out = np.full(target.shape, fill, dtype=data.dtype)
    sub = data[np.clip(src_rows, 0, source.height - 1)][:, np.clip(src_cols, 0, source.width - 1)]
    mask = row_ok[:, None] & col_ok[None, :]
    out[mask] = sub[mask]
    return out


def cells_by_label(labels: np.ndarray, count: int) -> List[Tuple[np.ndarray, np.ndarray]]:
    """(rows, cols) of the cells of each label 1..count-1 of a label grid, each in row-major order, from one
    sort of the labelled cells; label 0 (no label) gets none."""
    rows, cols = np.nonzero(labels)
    of = labels[rows, cols]
    order = np.argsort(of, kind="stable")
    rows, cols = rows[order], cols[order]
    bounds = np.searchsorted(of[order], np.arange(count + 1))
    return [(rows[bounds[k]:bounds[k + 1]], cols[bounds[k]:bounds[k + 1]]) for k in range(count)]
