"""Frontiers: free cells next to unknown space, grouped into clusters, filtered and scored.

A frontier cell is free and has an unknown 4-neighbour. 8-connected frontier cells form a
cluster with a size (m, cells x resolution), a centroid (m), and a goal cell: the cluster's
cell that is cheapest to reach from the robot (from a path-cost wave), or the one nearest
the centroid when no wave is given. Clusters smaller than ``min_size`` are dropped, and so
is any whose goal is on the blacklist (mapping/blacklist.py: within its tolerance of a goal given up).

Scoring (lower is better):
- ``nearest``: the original design's: the goal is the cluster's cell nearest the robot in a
  straight line that is clear of the blacklist (it marked single
  cells unreachable, not whole frontiers), scored by that distance.
- ``explore_lite``: potential_scale x straight-line distance - gain_scale x size (explore_lite's
  formula, which also uses the frontier's nearest point to the robot).
- ``path_gain`` (default): path cost to the goal cell on the grid - gain_weight x the unknown
  area (m^2) within ``gain_radius`` of the goal that a visit there could reveal (in line of sight
  when the occupied cells are given).

Under every scoring, enclosed pockets of unknown smaller than ``min_pocket`` (specks the laser
missed, ringed by mapped cells) and strips of unknown under three cells wide (between the beams of
a distant scan) make no frontier: nothing can hide there. Unknown space that reaches the edge of
the grid counts as unbounded.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, List, Optional, Tuple

import cv2
import numpy as np

from minitask5.common.gridgeom import GridGeometry, cells_by_label
from minitask5.mapping.blacklist import Blacklist
from minitask5.mapping.coverage import cells_in_sight

Point = Tuple[float, float]


@dataclass(frozen=True)
class Frontier:
    """A cluster of frontier cells: size (m), centroid and goal (m, map), goal cell, score."""

    size: float
    centroid: Point
    goal: Point
    goal_cell: Tuple[int, int]
    cells: int
    path_cost: float = np.inf
    gain: float = 0.0
    score: float = np.inf


@dataclass(frozen=True)
class FrontierConfig:
    min_size: float = 0.3  # m
    scoring: str = "path_gain"
    potential_scale: float = 3.0  # explore_lite
    gain_scale: float = 1.0  # explore_lite
    gain_weight: float = 1.5  # path_gain: metres of path a square metre of unknown is worth
    gain_radius: float = 1.5  # m
    min_pocket: float = 0.25  # m^2: smaller enclosed pockets of unknown (and thin strips, if > 0) make no frontier


SCORINGS = ("nearest", "explore_lite", "path_gain")


def frontier_mask(free: np.ndarray, unknown: np.ndarray) -> np.ndarray:
    """Free cells with at least one unknown 4-neighbour."""
    near_unknown = np.zeros_like(unknown)
    near_unknown[1:, :] |= unknown[:-1, :]
    near_unknown[:-1, :] |= unknown[1:, :]
    near_unknown[:, 1:] |= unknown[:, :-1]
    near_unknown[:, :-1] |= unknown[:, 1:]
    return free & near_unknown


def find_frontiers(free: np.ndarray, unknown: np.ndarray, geometry: GridGeometry, robot: Point,
                   config: FrontierConfig = FrontierConfig(), path_costs: Optional[np.ndarray] = None,
                   blacklist: Blacklist = Blacklist(), occupied: Optional[np.ndarray] = None) -> List[Frontier]:
    """Scored frontier clusters, best first. ``path_costs`` (H, W): cost from the robot (inf = unreachable).

    With ``occupied`` (H, W bool), a path_gain frontier's gain is the unknown area in line of sight of its
    goal cell within ``gain_radius`` (unknown space behind a mapped wall cannot be revealed from there);
    without it, all unknown area in the square of half-side ``gain_radius``.
    """
    if config.scoring not in SCORINGS:
        raise ValueError(f"frontier scoring must be one of {', '.join(SCORINGS)}, got {config.scoring!r}")
    mask = frontier_cells(free, unknown, geometry, config.min_pocket).astype(np.uint8)
    count, labels, stats, centroids = cv2.connectedComponentsWithStats(mask, connectivity=8)
    if count <= 1:
        return []
    min_cells = config.min_size / geometry.resolution
    res = geometry.resolution
    gain_of = _gain_rule(unknown, occupied, geometry, config)
    frontiers = []
    for label, (r, c) in enumerate(cells_by_label(labels, count)):
        cells = stats[label, cv2.CC_STAT_AREA]
        if label == 0 or cells < min_cells:
            continue
        picked = _goal_cell(r, c, centroids[label], geometry, robot, config, path_costs, blacklist)
        if picked is None:
            continue
        pick, path_cost = picked
        goal = geometry.center_of(int(r[pick]), int(c[pick]))
        if goal in blacklist:
            continue
        centroid = (geometry.origin_x + (centroids[label][0] + 0.5) * res,
                    geometry.origin_y + (centroids[label][1] + 0.5) * res)
        frontier = Frontier(cells * res, centroid, goal, (int(r[pick]), int(c[pick])), int(cells), path_cost,
                            gain_of(int(r[pick]), int(c[pick])))
        frontiers.append(_scored(frontier, r, c, geometry, robot, config))
    frontiers.sort(key=lambda f: f.score)
    return frontiers


def _gain_rule(unknown: np.ndarray, occupied: Optional[np.ndarray], geometry: GridGeometry,
               config: FrontierConfig) -> Callable[[int, int], float]:
    """The gain (m^2) of a frontier whose goal is the cell (row, col): path_gain's unknown area in line of sight
    (with ``occupied``) or in the square of half-side ``gain_radius``; 0 for the other scorings."""
    if config.scoring != "path_gain":
        return lambda row, col: 0.0
    if occupied is None:
        gain_map = _unknown_area_map(unknown, geometry, config.gain_radius)
        return lambda row, col: float(gain_map[row, col])
    # a one-cell diagonal wall has corner gaps a ray slips through: close them for the line of sight
    blocking = cv2.dilate(occupied.astype(np.uint8), np.ones((2, 2), np.uint8)).astype(bool)
    return lambda row, col: visible_unknown_area(unknown, blocking, geometry, (row, col), config.gain_radius)


def _goal_cell(rows: np.ndarray, cols: np.ndarray, centroid: np.ndarray, geometry: GridGeometry, robot: Point,
               config: FrontierConfig, path_costs: Optional[np.ndarray], blacklist: Blacklist
               ) -> Optional[Tuple[int, float]]:
    """(index into the cluster's cells, path cost) of its goal cell, None if it has none: the nearest open
    cell ("nearest"), the cheapest cell to reach away from goals given up or visited (with ``path_costs``), else
    the cell nearest the centroid (column, row)."""
    if config.scoring == "nearest":
        pick = _nearest_open_cell(rows, cols, geometry, robot, blacklist)
        return None if pick is None else (pick, np.inf)
    if path_costs is not None:
        reach = np.where(blacklist.clear_of(geometry.centers_of(rows, cols)), path_costs[rows, cols], np.inf)
        pick = int(np.argmin(reach))
        return (pick, float(reach[pick])) if np.isfinite(reach[pick]) else None
    return int(np.argmin((cols - centroid[0]) ** 2 + (rows - centroid[1]) ** 2)), np.inf


def _scored(f: Frontier, rows: np.ndarray, cols: np.ndarray, geometry: GridGeometry, robot: Point,
            config: FrontierConfig) -> Frontier:
    if config.scoring == "nearest":
        score = float(np.hypot(f.goal[0] - robot[0], f.goal[1] - robot[1]))
    elif config.scoring == "explore_lite":
        points = geometry.centers_of(rows, cols)
        distance = float(np.min(np.hypot(points[:, 0] - robot[0], points[:, 1] - robot[1])))
        score = config.potential_scale * distance - config.gain_scale * f.size
    else:
        cost = f.path_cost if np.isfinite(f.path_cost) else float(np.hypot(f.goal[0] - robot[0], f.goal[1] - robot[1]))
        score = cost - config.gain_weight * f.gain
    return Frontier(f.size, f.centroid, f.goal, f.goal_cell, f.cells, f.path_cost, f.gain, score)


def _nearest_open_cell(rows: np.ndarray, cols: np.ndarray, geometry: GridGeometry, robot: Point,
                       blacklist: Blacklist) -> Optional[int]:
    """Index of the cell (rows[i], cols[i]) nearest ``robot`` (m) and clear of the blacklist, or None."""
    points = geometry.centers_of(rows, cols)
    open_cells = blacklist.clear_of(points)
    if not open_cells.any():
        return None
    distance = np.where(open_cells, np.hypot(points[:, 0] - robot[0], points[:, 1] - robot[1]), np.inf)
    return int(np.argmin(distance))


def frontier_cells(free: np.ndarray, unknown: np.ndarray, geometry: GridGeometry, min_pocket: float) -> np.ndarray:
    """Free cells next to unknown space worth exploring (see :func:`substantial_unknown`); the specks and
    strips left out count as free, so that a frontier they cut into pieces stays whole."""
    substantial = substantial_unknown(unknown, geometry, min_pocket)
    return frontier_mask(free | (unknown & ~substantial), substantial)


def substantial_unknown(unknown: np.ndarray, geometry: GridGeometry, min_pocket: float) -> np.ndarray:
    """The unknown cells worth a frontier: without pockets under ``min_pocket`` (m^2) ringed by mapped cells,
    and (when ``min_pocket`` > 0) without strips under three cells wide: the unobserved cells between the
    beams of a distant scan, or along a wall the beams only grazed."""
    if min_pocket <= 0.0:
        return unknown
    pocket_of, pocket_area = unknown_pockets(unknown, geometry)
    kept = (unknown & (pocket_area[pocket_of] >= min_pocket)).astype(np.uint8)
    return cv2.morphologyEx(kept, cv2.MORPH_OPEN, np.ones((3, 3), np.uint8)).astype(bool)


def unknown_pockets(unknown: np.ndarray, geometry: GridGeometry) -> Tuple[np.ndarray, np.ndarray]:
    """4-connected regions of unknown cells: each cell's label (0: known) and each label's area (m^2);
    a region that touches the edge of the grid has an infinite area (it goes on beyond)."""
    count, labels, stats, _ = cv2.connectedComponentsWithStats(unknown.astype(np.uint8), connectivity=4)
    area = stats[:, cv2.CC_STAT_AREA].astype(float) * geometry.resolution ** 2
    edge = np.unique(np.concatenate([labels[0, :], labels[-1, :], labels[:, 0], labels[:, -1]]))
    area[edge] = np.inf
    area[0] = 0.0
    return labels, area


def visible_unknown_area(unknown: np.ndarray, occupied: np.ndarray, geometry: GridGeometry, cell: Tuple[int, int],
                         radius: float) -> float:
    """Unknown area (m^2) within ``radius`` (m) of ``cell`` that a sensor at the cell could see.

    Rays fan out all round, about one per cell of the outer circle, in steps of one cell; a ray stops at
    the first occupied cell (rays pass between the corners of diagonal neighbours: close such gaps in
    ``occupied`` first, as :func:`find_frontiers` does). Unknown cells do not block (they may well be free).
    """
    res = geometry.resolution
    rays = max(8, int(np.ceil(2.0 * np.pi * radius / res)))
    angles = np.linspace(0.0, 2.0 * np.pi, rays, endpoint=False)
    x, y = geometry.center_of(*cell)
    return float(cells_in_sight(occupied, geometry, x, y, angles, radius, res, unknown).size) * res ** 2


def _unknown_area_map(unknown: np.ndarray, geometry: GridGeometry, radius: float) -> np.ndarray:
    """Unknown area (m^2) within a square of half-side ``radius`` around every cell (box filter)."""
    side = 2 * int(round(radius / geometry.resolution)) + 1
    counts = cv2.boxFilter(unknown.astype(np.float32), -1, (side, side), normalize=False,
                           borderType=cv2.BORDER_CONSTANT)
    return counts * geometry.resolution ** 2
