"""A log-odds occupancy grid updated from every beam of every scan, with vectorised ray tracing.

Each scan lowers the log-odds of every cell a beam crosses (free) and raises it at the cell
each beam ends in (occupied); a beam with no return clears up to ``max_free_range``. Each
cell changes at most once per scan, and a hit beats a crossing. The beams are traced as
4-connected lines (no diagonal gaps between neighbouring beams), all in one OpenCV call. The grid grows (by whole
``grow_step`` metres) to hold whatever a scan reaches, unless its extent is fixed. Exports
nav_msgs/OccupancyGrid values: -1 never observed, else the occupancy probability 0..100.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Tuple

import cv2
import numpy as np

from minitask5.gridgeom import GridGeometry
from minitask5.maps import GridMap
from minitask5.scan import ScanPoints

Extent = Tuple[float, float, float, float]


@dataclass(frozen=True)
class GridConfig:
    """Cell size (m), extent (m), and the log-odds model."""

    resolution: float = 0.05
    initial_extent: Extent = (-5.0, -5.0, 5.0, 5.0)  # xmin, ymin, xmax, ymax in map
    fixed_extent: bool = False  # True: never grow; beams leaving the grid are cut at its edge
    grow_step: float = 2.0  # m added on a side that must grow
    log_odds_hit: float = 0.85
    log_odds_miss: float = -0.4
    log_odds_min: float = -4.0
    log_odds_max: float = 4.0
    max_free_range: float = 3.5  # m cleared along a beam with no return
    occupied_probability: float = 0.65
    free_probability: float = 0.35


def _geometry_for(extent: Extent, resolution: float) -> GridGeometry:
    xmin, ymin, xmax, ymax = extent
    width = int(math.ceil((xmax - xmin) / resolution - 1e-9))
    height = int(math.ceil((ymax - ymin) / resolution - 1e-9))
    return GridGeometry(resolution, xmin, ymin, width, height)


class OccupancyGrid:
    """Log-odds occupancy on a growing grid in ``map``."""

    def __init__(self, config: GridConfig = GridConfig()):
        self.config = config
        self.geometry = _geometry_for(config.initial_extent, config.resolution)
        self.log_odds = np.zeros(self.geometry.shape, dtype=np.float32)
        self.observed = np.zeros(self.geometry.shape, dtype=bool)
        self._stamp = np.zeros(self.geometry.shape, dtype=np.int32)
        self._scans = 0
        self.version = 0  # bumps on every change, for consumers that cache

    # ----------------------------------------------------------------- growth

    def ensure_contains(self, points: np.ndarray) -> bool:
        """Grow the grid (unless fixed) so that ``points`` (N, 2) m lie inside; True if it grew."""
        if self.config.fixed_extent or points.size == 0:
            return False
        g = self.geometry
        xmin, ymin = g.origin_x, g.origin_y
        xmax, ymax = xmin + g.width * g.resolution, ymin + g.height * g.resolution
        lo, hi = points.min(axis=0), points.max(axis=0)
        step = self.config.grow_step
        new = (xmin - step * math.ceil(max(0.0, xmin - lo[0]) / step),
               ymin - step * math.ceil(max(0.0, ymin - lo[1]) / step),
               xmax + step * math.ceil(max(0.0, hi[0] - xmax + 1e-9) / step),
               ymax + step * math.ceil(max(0.0, hi[1] - ymax + 1e-9) / step))
        if new == (xmin, ymin, xmax, ymax):
            return False
        geometry = GridGeometry(g.resolution, new[0], new[1], int(round((new[2] - new[0]) / g.resolution)),
                                int(round((new[3] - new[1]) / g.resolution)))
        col0 = int(round((xmin - new[0]) / g.resolution))
        row0 = int(round((ymin - new[1]) / g.resolution))
        for name, dtype in (("log_odds", np.float32), ("observed", bool), ("_stamp", np.int32)):
            grown = np.zeros(geometry.shape, dtype=dtype)
            grown[row0:row0 + g.height, col0:col0 + g.width] = getattr(self, name)
            setattr(self, name, grown)
        self.geometry = geometry
        return True

    # ----------------------------------------------------------------- updates

    def update(self, laser_pose: Tuple[float, float, float], scan: ScanPoints, max_free_range: Optional[float] = None
               ) -> None:
        """Integrate one classified scan taken from ``laser_pose`` (x, y, yaw in map)."""
        x, y, yaw = laser_pose
        origin = np.array([x, y])
        c, s = math.cos(yaw), math.sin(yaw)
        hits = origin + scan.hits @ np.array([[c, s], [-s, c]])
        reach = self.config.max_free_range if max_free_range is None else max_free_range
        angles = scan.no_return_angles + yaw
        open_ends = origin + reach * np.stack([np.cos(angles), np.sin(angles)], axis=1)
        ends = np.concatenate([hits, open_ends])
        self.ensure_contains(np.concatenate([ends, origin[None, :]]))
        self._scans += 1
        log_odds, observed, stamp = self.log_odds.reshape(-1), self.observed.reshape(-1), self._stamp.reshape(-1)
        hit_index = self._flat_cells(hits)
        stamp[hit_index] = self._scans
        free_index = self._crossed_cells(origin, ends)
        free_index = free_index[stamp[free_index] != self._scans]
        cfg = self.config
        log_odds[free_index] = np.maximum(log_odds[free_index] + cfg.log_odds_miss, cfg.log_odds_min)
        log_odds[hit_index] = np.minimum(log_odds[hit_index] + cfg.log_odds_hit, cfg.log_odds_max)
        observed[free_index] = True
        observed[hit_index] = True
        self.version += 1

    def _flat_cells(self, points: np.ndarray) -> np.ndarray:
        rows, cols = self.geometry.cells_of(points)
        keep = self.geometry.inside(rows, cols)
        return rows[keep] * self.geometry.width + cols[keep]

    def _crossed_cells(self, origin: np.ndarray, ends: np.ndarray) -> np.ndarray:
        """Flat indices of the cells the beams cross, end cells included (the caller lets hits win).

        All beams are drawn at once as 4-connected lines (OpenCV, sub-cell precise
        endpoints) into a scratch window around them; each cell appears once.
        """
        if ends.shape[0] == 0:
            return np.zeros(0, dtype=np.int64)
        g = self.geometry
        cells = (np.concatenate([ends, origin[None, :]]) - (g.origin_x, g.origin_y)) / g.resolution
        low = np.clip(np.floor(cells.min(axis=0)).astype(int) - 1, 0, (g.width - 1, g.height - 1))
        high = np.clip(np.floor(cells.max(axis=0)).astype(int) + 2, 1, (g.width, g.height))
        window = np.zeros((high[1] - low[1], high[0] - low[0]), dtype=np.uint8)
        # OpenCV puts pixel centres on integers; 4 fractional bits keep the endpoints sub-cell exact
        fixed = np.round((cells - low - 0.5) * 16.0).astype(np.int32)
        lines = np.stack([np.broadcast_to(fixed[-1], (len(ends), 2)), fixed[:-1]], axis=1)
        cv2.polylines(window, lines, False, 1, 1, cv2.LINE_4, 4)
        drawn = cv2.findNonZero(window)  # (N, 1, 2) as x, y; much faster than np.nonzero
        if drawn is None:
            return np.zeros(0, dtype=np.int64)
        drawn = drawn.reshape(-1, 2).astype(np.int64)
        return (drawn[:, 1] + low[1]) * g.width + (drawn[:, 0] + low[0])

    def seed(self, prebuilt: GridMap) -> None:
        """Start from a prebuilt map (nav_msgs values): occupied and free cells are taken as certain."""
        rows, cols = np.nonzero(prebuilt.data >= 0)
        centres = np.stack([prebuilt.origin[0] + (cols + 0.5) * prebuilt.resolution,
                            prebuilt.origin[1] + (rows + 0.5) * prebuilt.resolution], axis=1)
        self.ensure_contains(centres)
        index = self._flat_cells(centres)
        keep = self.geometry.inside(*self.geometry.cells_of(centres))
        values = prebuilt.data[rows, cols][keep]
        cfg = self.config
        self.log_odds.flat[index] = np.where(values >= 50, cfg.log_odds_max, cfg.log_odds_min)
        self.observed.flat[index] = True
        self.version += 1

    # ----------------------------------------------------------------- views

    def probabilities(self) -> np.ndarray:
        return 1.0 / (1.0 + np.exp(-self.log_odds))

    def to_int8(self) -> np.ndarray:
        """nav_msgs/OccupancyGrid data: -1 never observed, else round(100 x occupancy probability)."""
        data = np.round(100.0 * self.probabilities()).astype(np.int8)
        data[~self.observed] = -1
        return data

    def occupied(self) -> np.ndarray:
        return self.observed & (self.log_odds > _logit(self.config.occupied_probability))

    def free(self) -> np.ndarray:
        return self.observed & (self.log_odds < _logit(self.config.free_probability))

    def unknown(self) -> np.ndarray:
        return ~self.observed


def _logit(p: float) -> float:
    return math.log(p / (1.0 - p))
