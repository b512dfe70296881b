"""A log-odds occupancy grid updated from every beam of every scan, with vectorised ray tracing.

Each scan lowers the log-odds of every cell a beam crosses (free) and raises it at the cell
each beam ends in (occupied); a beam with no return clears up to ``max_free_range``, or up to the
first cell the grid holds as occupied on its way: a missing return does not prove a wall absent
(a dark or shiny wall loses returns, and the LDS-01 reads those as no return), while a hit
beyond a wall does. Each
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

from minitask5.common.gridgeom import GridGeometry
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
    no_return_stops_at_walls: bool = True  # a beam with no return clears only up to the first occupied cell
    occupied_probability: float = 0.65
    free_probability: float = 0.35
    # Frontier search reads a cell crossed once (and never hit) as open: the band a moving laser
    # crosses only once at the end of its range would otherwise hide the frontier behind it.
    frontier_free_probability: float = 0.45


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
        self.version = 0  # bumps on every change, for consumers that cache
        # log-odds change per window label (0 untouched, 1 crossed: free, 2 hit: occupied), as a cv2.LUT table
        self._label_delta = np.zeros(256, dtype=np.float32)
        self._label_delta[1:3] = config.log_odds_miss, config.log_odds_hit

    # ----------------------------------------------------------------- growth

    def ensure_contains(self, points: np.ndarray) -> bool:
        """Grow the grid (unless fixed) so that ``points`` (N, 2) m lie inside; True if it grew."""
        if self.config.fixed_extent or points.size == 0:
            return False
        return self._ensure_box(points.min(axis=0), points.max(axis=0))

    def _ensure_box(self, lo, hi) -> bool:
        """Grow (unless fixed) to hold the box from ``lo`` to ``hi`` (x, y) m; True if it grew."""
        if self.config.fixed_extent:
            return False
        g = self.geometry
        xmin, ymin = g.origin_x, g.origin_y
        xmax, ymax = xmin + g.width * g.resolution, ymin + g.height * g.resolution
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
        for name, dtype in (("log_odds", np.float32), ("observed", bool)):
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
        n_hits, n_open = len(scan.hit_ranges), len(scan.no_return_angles)
        if n_hits + n_open == 0:
            return
        reach = self.config.max_free_range if max_free_range is None else max_free_range
        angles = np.concatenate((scan.hit_angles, scan.no_return_angles))
        angles += yaw
        open_lengths = np.full(n_open, reach)
        if self.config.no_return_stops_at_walls and n_open:
            open_lengths = self._clear_lengths(x, y, angles[n_hits:], reach)
        lengths = np.concatenate((scan.hit_ranges, open_lengths))
        end_x = np.cos(angles)
        end_x *= lengths
        end_x += x
        end_y = np.sin(angles)
        end_y *= lengths
        end_y += y
        lo = (min(float(end_x.min()), x), min(float(end_y.min()), y))
        hi = (max(float(end_x.max()), x), max(float(end_y.max()), y))
        self._ensure_box(lo, hi)
        (r0, c0), labels = self._beam_window((x, y), end_x, end_y, n_hits, lo, hi)
        rows, cols = slice(r0, r0 + labels.shape[0]), slice(c0, c0 + labels.shape[1])
        log_odds = self.log_odds[rows, cols]
        log_odds += cv2.LUT(labels, self._label_delta)  # a quarter of numpy's fancy-indexing time
        np.maximum(log_odds, self.config.log_odds_min, out=log_odds)  # np.clip is several times slower
        np.minimum(log_odds, self.config.log_odds_max, out=log_odds)
        self.observed[rows, cols] |= labels > 0
        self.version += 1

    def _clear_lengths(self, x: float, y: float, angles: np.ndarray, reach: float) -> np.ndarray:
        """How far (m) each beam from (x, y) at map ``angles`` runs before a cell the grid holds as
        occupied (``reach`` where none is): sampled every half cell."""
        g = self.geometry
        distances = np.arange(0.5 * g.resolution, reach, 0.5 * g.resolution)
        px = x + np.cos(angles)[:, None] * distances[None, :]
        py = y + np.sin(angles)[:, None] * distances[None, :]
        cols = np.floor((px - g.origin_x) / g.resolution).astype(np.intp)
        rows = np.floor((py - g.origin_y) / g.resolution).astype(np.intp)
        inside = (rows >= 0) & (rows < g.height) & (cols >= 0) & (cols < g.width)
        walls = np.zeros(px.shape, dtype=bool)
        occupied = self.occupied()
        walls[inside] = occupied[rows[inside], cols[inside]]
        first = np.where(walls.any(axis=1), walls.argmax(axis=1), distances.size)
        stop = np.append(distances, reach)[first] - g.resolution  # end the beam a cell short of the wall
        return np.clip(stop, 0.0, reach)

    def _beam_window(self, origin: Tuple[float, float], end_x: np.ndarray, end_y: np.ndarray, n_hits: int,
                     lo: Tuple[float, float], hi: Tuple[float, float]) -> Tuple[Tuple[int, int], np.ndarray]:
        """Label the cells the beams touch inside the smallest grid window around them.

        Returns ((row0, col0) of the window, uint8 labels: 0 untouched, 1 crossed, 2 hit). All beams
        (origin to each end, m in map) are drawn at once as 4-connected lines (OpenCV, sub-cell
        precise endpoints), end cells included; then the first ``n_hits`` end cells are set to hit,
        so a hit beats a crossing and each cell changes at most once per scan. ``lo`` and ``hi``
        bound the beams and the origin (x, y) m; the window is cut at the grid's edge.
        """
        g = self.geometry
        to_cells = 1.0 / g.resolution
        c0 = max(0, min(int((lo[0] - g.origin_x) * to_cells) - 1, g.width - 1))
        r0 = max(0, min(int((lo[1] - g.origin_y) * to_cells) - 1, g.height - 1))
        c1 = max(1, min(int((hi[0] - g.origin_x) * to_cells) + 2, g.width))
        r1 = max(1, min(int((hi[1] - g.origin_y) * to_cells) + 2, g.height))
        labels = np.zeros((r1 - r0, c1 - c0), dtype=np.uint8)
        # OpenCV puts pixel centres on integers; 4 fractional bits keep the endpoints sub-cell exact
        to_fixed = 16.0 * to_cells
        corner_x, corner_y = g.origin_x + (c0 + 0.5) * g.resolution, g.origin_y + (r0 + 0.5) * g.resolution
        lines = np.empty((len(end_x), 2, 2), dtype=np.int32)
        lines[:, 0] = (round((origin[0] - corner_x) * to_fixed), round((origin[1] - corner_y) * to_fixed))
        np.rint((end_x - corner_x) * to_fixed, out=lines[:, 1, 0], casting="unsafe")
        np.rint((end_y - corner_y) * to_fixed, out=lines[:, 1, 1], casting="unsafe")
        cv2.polylines(labels, lines, False, 1, 1, cv2.LINE_4, 4)
        hit_cols = np.floor((end_x[:n_hits] - g.origin_x) * to_cells).astype(np.intp) - c0
        hit_rows = np.floor((end_y[:n_hits] - g.origin_y) * to_cells).astype(np.intp) - r0
        if self.config.fixed_extent:  # ends beyond the grid's edge lie outside the window
            keep = (hit_rows >= 0) & (hit_rows < labels.shape[0]) & (hit_cols >= 0) & (hit_cols < labels.shape[1])
            hit_rows, hit_cols = hit_rows[keep], hit_cols[keep]
        labels[hit_rows, hit_cols] = 2
        return (r0, c0), labels

    def _flat_cells(self, points: np.ndarray) -> np.ndarray:
        rows, cols = self.geometry.cells_of(points)
        keep = self.geometry.inside(rows, cols)
        return rows[keep] * self.geometry.width + cols[keep]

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

    def frontier_free(self) -> np.ndarray:
        """Observed cells open enough to stand on a frontier (threshold ``frontier_free_probability``)."""
        return self.observed & (self.log_odds < _logit(self.config.frontier_free_probability))

    def unknown(self) -> np.ndarray:
        return ~self.observed


def _logit(p: float) -> float:
    return math.log(p / (1.0 - p))
