"""Blue floor tiles: blue pixels below the horizon projected onto the floor, into a keepout layer.

A blue pixel is floor only if its blue region lies wholly below the horizon (a region that
reaches the horizon stands up: the postbox), it is within ``max_range`` on the floor, and it
is nearer than what the laser sees along its bearing (a standing blue thing is hit by the
laser at or before the floor point its pixels would project to) by :func:`wall_margin`:
``laser_margin`` (the laser's noise, the bearing bins of its lookup) and the floor one image row
spans there (a standing thing's lowest row projects within half a row of its foot). A fixed
0.15 m hid a tile's strip in front of a wall from the camera (hard_11: the body turned onto it)
while the coverage counted it seen.
Every accepted pixel marks the cell under its floor point, so the layer holds the tile's
extent, not a centroid; a cell becomes keepout after ``min_hits`` marks.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import List, Tuple

import cv2
import numpy as np

from minitask5.common.gridgeom import GridGeometry
from minitask5.perception.camera_model import CameraPose, Intrinsics, floor_points

# a patch of keepout that covers this share of its least rectangle is a tile seen in part, and fills that rectangle:
# a corner seen at a glancing angle gets fewer marks than the rest (hard_11 left a 0.1 m square of a tile's corner
# out, and a turn on the spot beside it swept the body's rear corner over the tile); two tiles in an L cover less
RECTANGLE_SHARE = 0.85


@dataclass(frozen=True)
class TileConfig:
    max_range: float = 2.0  # m: farther floor points are too foreshortened to place
    horizon_margin: int = 3  # px below the horizon before a pixel can be floor
    laser_margin: float = 0.05  # m: a floor point must be this much nearer than the laser's hit, plus
    laser_margin_rows: float = 1.0  # image rows of floor at the point's distance (foreshortening)
    pixel_step: int = 2  # use every n-th pixel in each direction
    min_hits: int = 2


def tile_points(blue_mask: np.ndarray, intrinsics: Intrinsics, pose: CameraPose, laser_range_at,
                config: TileConfig = TileConfig()) -> np.ndarray:
    """Map points (N, 2) of blue floor pixels. ``laser_range_at(bearings) -> ranges`` (m, inf if none)."""
    step = config.pixel_step
    return sampled_tile_points(blue_mask[::step, ::step], intrinsics, pose, laser_range_at, config)


def sampled_tile_points(sampled_mask: np.ndarray, intrinsics: Intrinsics, pose: CameraPose, laser_range_at,
                        config: TileConfig = TileConfig()) -> np.ndarray:
    """As :func:`tile_points`, of the blue mask's every ``pixel_step``-th pixel in each direction."""
    step = config.pixel_step
    sampled = np.ascontiguousarray(sampled_mask).astype(np.uint8)
    x0, y0, width, height = cv2.boundingRect(sampled)  # labelled there only: the same regions, the same order
    if width == 0:
        return np.zeros((0, 2))
    blue = sampled[y0:y0 + height, x0:x0 + width]
    count, labels, stats, _ = cv2.connectedComponentsWithStats(blue, connectivity=8)
    # a blue region that reaches the horizon stands up (a postbox, a blue wall): none of it is floor
    horizon_row = (intrinsics.cy + config.horizon_margin) / step
    standing = np.zeros(count, dtype=bool)
    standing[1:] = stats[1:, cv2.CC_STAT_TOP] + y0 <= horizon_row
    rows, cols = np.nonzero(blue)
    keep = ~standing[labels[rows, cols]]
    v = (rows[keep] + y0) * step + 0.5
    u = (cols[keep] + x0) * step + 0.5
    if u.size == 0:
        return np.zeros((0, 2))
    points = floor_points(intrinsics, pose, u, v)
    dx, dy = points[:, 0] - pose.x, points[:, 1] - pose.y
    distance = np.hypot(dx, dy)
    bearings = np.arctan2(dy, dx) - pose.yaw
    laser = np.asarray(laser_range_at(np.arctan2(np.sin(bearings), np.cos(bearings))), dtype=float)
    margin = wall_margin(distance, intrinsics.fy, pose.height, config)
    keep = (distance <= config.max_range) & (distance < laser - margin)
    return points[keep]


def wall_margin(distance: np.ndarray, fy: float, height: float, config: TileConfig = TileConfig()) -> np.ndarray:
    """How much nearer (m) than the laser's hit a floor point at ``distance`` m must be to count as floor: a
    camera ``fy`` px focal, ``height`` m above the floor sees d^2 / (fy h) m of floor per image row there."""
    distance = np.asarray(distance, dtype=float)
    return config.laser_margin + config.laser_margin_rows * distance ** 2 / (fy * max(height, 1e-3))


class KeepoutLayer:
    """Tile evidence per cell on a grid that may grow; cells with enough marks are keepout."""

    def __init__(self, geometry: GridGeometry, config: TileConfig = TileConfig()):
        self.geometry = geometry
        self.config = config
        self.hits = np.zeros(geometry.shape, dtype=np.uint16)
        self.version = 0
        self._mask = np.zeros(geometry.shape, dtype=bool)
        self._mask_key: Tuple[int, int] = (-1, 0)  # (version, hits' id) the mask was made from

    def regrid(self, geometry: GridGeometry) -> None:
        if geometry.same_as(self.geometry):
            return
        grown = np.zeros(geometry.shape, dtype=np.uint16)
        col0 = int(round((self.geometry.origin_x - geometry.origin_x) / geometry.resolution))
        row0 = int(round((self.geometry.origin_y - geometry.origin_y) / geometry.resolution))
        grown[row0:row0 + self.geometry.height, col0:col0 + self.geometry.width] = self.hits
        self.hits, self.geometry = grown, geometry
        self.version += 1

    def add(self, points: np.ndarray) -> int:
        """Mark the cells under ``points``; returns how many cells became keepout."""
        if len(points) == 0:
            return 0
        rows, cols = self.geometry.cells_of(points)
        keep = self.geometry.inside(rows, cols)
        flat = np.unique(rows[keep] * self.geometry.width + cols[keep])
        before = int(np.count_nonzero(self._marked()))
        self.hits.flat[flat] = np.minimum(self.hits.flat[flat].astype(np.int64) + 1, 65535)
        added = int(np.count_nonzero(self._marked())) - before
        if added:
            self.version += 1
        return added

    def mask(self) -> np.ndarray:
        """Keepout cells (bool grid): those with ``min_hits`` marks, each patch that is nearly a rectangle filled
        to it (RECTANGLE_SHARE); recomputed only when the layer changes."""
        key = (self.version, id(self.hits))
        if self._mask_key != key:
            self._mask, self._mask_key = _rectangles_filled(self._marked()), key
        return self._mask

    def _marked(self) -> np.ndarray:
        return self.hits >= self.config.min_hits

    def to_int8(self) -> np.ndarray:
        """OccupancyGrid data for a costmap's static layer: 100 on tiles, 0 elsewhere."""
        return np.where(self.mask(), 100, 0).astype(np.int8)


def _rectangles_filled(marked: np.ndarray) -> np.ndarray:
    """``marked`` (bool grid) with each 8-connected patch that covers RECTANGLE_SHARE of its least (rotated)
    rectangle filled to that rectangle."""
    out = marked.copy()
    if not marked.any():
        return out
    count, labels, stats, _ = cv2.connectedComponentsWithStats(marked.astype(np.uint8), connectivity=8)
    for label in range(1, count):
        x, y, w, h, area = (int(v) for v in stats[label])
        if area < 4:
            continue
        rows, cols = np.nonzero(labels[y:y + h, x:x + w] == label)
        # the least rectangle round the cells' centres, grown by a quarter cell a side: every cell whose centre it
        # holds is filled, and a yawed tile's staircase of cells does not make it larger than the tile
        (cx, cy), (rw, rh), angle = cv2.minAreaRect(np.stack([cols + 0.5, rows + 0.5], axis=1).astype(np.float32))
        half_w, half_h = (rw + 0.5) / 2.0, (rh + 0.5) / 2.0
        if area < RECTANGLE_SHARE * 4.0 * half_w * half_h:
            continue
        # a yawed rectangle's corners reach past the patch's bounding box: a cell round it is looked at too
        r0, r1, c0, c1 = max(0, y - 1), min(out.shape[0], y + h + 1), max(0, x - 1), min(out.shape[1], x + w + 1)
        centre_rows, centre_cols = np.mgrid[r0 - y:r1 - y, c0 - x:c1 - x] + 0.5
        c, s = math.cos(math.radians(angle)), math.sin(math.radians(angle))
        dx, dy = centre_cols - cx, centre_rows - cy
        out[r0:r1, c0:c1] |= (np.abs(c * dx + s * dy) <= half_w) & (np.abs(-s * dx + c * dy) <= half_h)
    return out


def ranges_by_bearing(laser_points_map: np.ndarray, pose: CameraPose, bins: int = 360):
    """A function from bearings (rad, relative to the camera) to the nearest laser hit (m) in that direction (its
    table is made at the first call: most images hold nothing to look up)."""
    table: List[np.ndarray] = []

    def lookup(bearings: np.ndarray) -> np.ndarray:
        if not table:
            table.append(_nearest_by_bearing(laser_points_map, pose, bins))
        index = ((np.asarray(bearings) + np.pi) / (2 * np.pi) * bins).astype(int) % bins
        return table[0][index]

    return lookup


def _nearest_by_bearing(laser_points_map: np.ndarray, pose: CameraPose, bins: int) -> np.ndarray:
    """The nearest laser hit (m) in each of ``bins`` bearing bins round the camera (inf: none)."""
    table = np.full(bins, np.inf)
    if laser_points_map.size:
        dx, dy = laser_points_map[:, 0] - pose.x, laser_points_map[:, 1] - pose.y
        bearing = np.arctan2(dy, dx) - pose.yaw
        index = ((np.arctan2(np.sin(bearing), np.cos(bearing)) + np.pi) / (2 * np.pi) * bins).astype(int) % bins
        np.minimum.at(table, index, np.hypot(dx, dy))
        # each bin takes the nearest hit within two bins either side: no gap between beams, and a blue
        # pixel at a standing object's edge is judged by the object, not by the floor beside it
        table = np.min(np.stack([np.roll(table, k) for k in range(-2, 3)]), axis=0)
    return table
