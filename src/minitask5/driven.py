"""Where the robot has driven: cells its centre occupied, which stay open to plans beside tiles.

The keepout band round a blue tile (the tile plus ~keepout_radius for the robot's centre, the
waffle's swept radius) is wider than the body needs to pass straight by: a robot that drove along a
tile before the camera placed it, or through a gap between a tile and a wall, would find its way
back closed once the band is drawn, and give up on everything behind it. So the band yields on the
cells the centre has been on, down to ``DRIVEN_TILE_CLEARANCE`` (half the body's width plus a margin,
so the body still keeps off the tile); the tile itself never yields. Positions in the grid's frame (m).
"""
from __future__ import annotations

from typing import Iterable, Tuple

import cv2
import numpy as np

from minitask5.gridgeom import GridGeometry
from minitask5.robot import WAFFLE

DRIVEN_TILE_CLEARANCE = WAFFLE.width / 2.0 + 0.02  # m from a tile the centre may keep on a driven cell


def driven_mask(geometry: GridGeometry, positions: Iterable[Tuple[float, float]], grow_cells: int = 1) -> np.ndarray:
    """Cells (bool grid) within ``grow_cells`` of a cell that one of ``positions`` (m) lies in."""
    mask = np.zeros(geometry.shape, dtype=bool)
    points = np.asarray(list(positions), dtype=float).reshape(-1, 2)
    if len(points) == 0:
        return mask
    rows, cols = geometry.cells_of(points)
    inside = geometry.inside(rows, cols)
    mask[rows[inside], cols[inside]] = True
    if grow_cells > 0:
        side = 2 * grow_cells + 1
        mask = cv2.dilate(mask.astype(np.uint8), np.ones((side, side), np.uint8)) > 0
    return mask


def clear_of_tiles(tile_distance: np.ndarray, driven: np.ndarray, keepout_radius: float) -> np.ndarray:
    """Cells where the robot's centre may be (bool grid): ``tile_distance`` (m, to the nearest tile cell's
    edge) over ``keepout_radius``, or over DRIVEN_TILE_CLEARANCE on a ``driven`` cell."""
    return (tile_distance > keepout_radius) | (driven & (tile_distance > DRIVEN_TILE_CLEARANCE))
