"""Where the robot has driven: cells its centre occupied, which stay open to plans beside tiles.

Round a blue tile the robot's centre keeps ``TILE_CLEARANCE`` (half the body's width plus
``TILE_MARGIN``: the footprint passing straight by stays 0.05 m off) as a hard limit, and nearer
cells beyond it cost more (the navigator's costmap inflates a tile as an obstacle). A robot that
drove along a tile before the camera placed it would still find its way back closed where it passed
nearer than that: so on the cells the centre has been on the limit yields further, down to
``DRIVEN_TILE_CLEARANCE`` (the body still keeps off the tile); the tile itself never yields. Positions
in the grid's frame (m).
"""
from __future__ import annotations

from typing import Iterable, Tuple

import cv2
import numpy as np

from minitask5.common.gridgeom import GridGeometry
from minitask5.robot import WAFFLE

DRIVEN_TILE_CLEARANCE = WAFFLE.width / 2.0 + 0.02  # m from a tile the centre may keep on a driven cell
TILE_MARGIN = 0.05  # m: the body passing straight by a tile keeps at least this far off it
TILE_CLEARANCE = WAFFLE.width / 2.0 + TILE_MARGIN  # m: the hard limit for the centre beside a tile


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


def clear_of_tiles(tile_distance: np.ndarray, driven: np.ndarray, clearance: float = TILE_CLEARANCE) -> np.ndarray:
    """Cells where the robot's centre may be (bool grid): ``tile_distance`` (m, to the nearest tile cell's
    edge) over ``clearance``, or over DRIVEN_TILE_CLEARANCE on a ``driven`` cell."""
    return (tile_distance > clearance) | (driven & (tile_distance > DRIVEN_TILE_CLEARANCE))


def grown_keepout(tiles: np.ndarray, margin: float, resolution: float, driven: np.ndarray,
                  reach: float = TILE_CLEARANCE) -> np.ndarray:
    """Tile cells (bool grid) grown by ``margin`` m, for a planner that keeps the centre only its inscribed
    radius off a lethal cell's centre (move_base), except within ``reach`` m of ``driven`` cells: there only the
    tile itself, so that the way the robot came in stays a way out (grown cells round a robot that drove close
    to a tile before it was seen put its own footprint in collision, and move_base could not move again)."""
    if margin <= 0.0 or not tiles.any():
        return tiles
    to_tile = cv2.distanceTransform((~tiles).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE) * resolution
    grown = to_tile <= margin + 1e-9
    if driven.any():
        to_path = cv2.distanceTransform((~driven).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE) * resolution
        grown &= to_path > reach
    return tiles | grown
