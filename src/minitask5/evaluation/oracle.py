"""A reference time-to-all-objects for a robot that knows the world and stops in front of each object.

It is a lower bound for a robot that must stop in front of every object, as the original design's did (an
approach to ``stop_distance`` before it announces); a robot that announces an object from farther away (the
explorer's default, within ``~detection_range`` of its camera) can beat it (explore_lite's policy on the
training world: 0.74 of it, session 29's table).

The robot must stop once in front of every object: at ``stop_distance`` from its surface (within
``tolerance``), on a cell it can stand on, with a clear line of sight to the object's centre. The
time is the shortest tour from the spawn through one such pose per object, along the grid (8-
connected Dijkstra over the true map, clearance of the body's inscribed radius), at the robot's
top speed, with turning and slowing taken as free. Stopping poses are sampled around each object
(``samples`` angular bins), so the tour is exact up to that sampling; the order and the poses are
chosen together (Held-Karp over objects x poses).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Sequence, Tuple

import cv2
import numpy as np

from minitask5.common.geometry import Circle
from minitask5.common.gridgraph import cost_wave, cost_waves
from minitask5.maps import OCCUPIED, GridMap, rasterize_tiles, rasterize_world
from minitask5.robot import WAFFLE
from minitask5.world import Solid, World


@dataclass(frozen=True)
class OracleConfig:
    """Clearances (m), the stop distance (m), the top speed (m/s) and the grid (m/cell)."""

    resolution: float = 0.05
    body_radius: float = WAFFLE.width / 2.0  # inscribed: the least clearance any path needs
    stop_distance: float = 0.5
    tolerance: float = 0.1
    speed: float = WAFFLE.max_linear_speed
    samples: int = 24  # stopping poses tried per object, one per angular bin around it


def standing_cells(world: World, config: OracleConfig = OracleConfig()) -> Tuple[GridMap, np.ndarray]:
    """The true map and where the robot's centre can be (bool grid): free, clear of solids and tiles."""
    grid = rasterize_world(world, config.resolution)
    tiles = rasterize_tiles(world, config.resolution).data == OCCUPIED
    blocked = (grid.data == OCCUPIED) | tiles
    clearance = cv2.distanceTransform((~blocked).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    return grid, (grid.data == 0) & (clearance * config.resolution > config.body_radius)


def _surface_distance(obj: Solid, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    shape = obj.footprint
    if isinstance(shape, Circle):
        return np.hypot(xs - shape.center[0], ys - shape.center[1]) - shape.radius
    # a box: distance to the rectangle in its own frame
    c, s = math.cos(obj.yaw), math.sin(obj.yaw)
    dx, dy = xs - obj.center[0], ys - obj.center[1]
    u, v = np.abs(c * dx + s * dy) - obj.size[0] / 2.0, np.abs(-s * dx + c * dy) - obj.size[1] / 2.0
    return np.hypot(np.maximum(u, 0.0), np.maximum(v, 0.0)) + np.minimum(np.maximum(u, v), 0.0)


def _line_of_sight(grid: GridMap, occupied: np.ndarray, cells: np.ndarray, target: Tuple[float, float],
                   own: np.ndarray) -> np.ndarray:
    """Which ``cells`` (N, 2 rows/cols) see ``target`` without crossing an occupied cell not in ``own``."""
    blocking = occupied & ~own
    xs = grid.origin[0] + (cells[:, 1] + 0.5) * grid.resolution
    ys = grid.origin[1] + (cells[:, 0] + 0.5) * grid.resolution
    lengths = np.hypot(target[0] - xs, target[1] - ys)
    steps = np.linspace(0.0, 1.0, max(2, int(np.ceil(lengths.max() / (grid.resolution / 2.0))) + 1))
    px = xs[:, None] + (target[0] - xs)[:, None] * steps[None, :]
    py = ys[:, None] + (target[1] - ys)[:, None] * steps[None, :]
    rows = np.clip(np.floor((py - grid.origin[1]) / grid.resolution).astype(int), 0, grid.height - 1)
    cols = np.clip(np.floor((px - grid.origin[0]) / grid.resolution).astype(int), 0, grid.width - 1)
    return ~blocking[rows, cols].any(axis=1)


def stopping_cells(world: World, obj: Solid, grid: GridMap, standing: np.ndarray,
                   config: OracleConfig = OracleConfig()) -> np.ndarray:
    """Cells (N, 2: row, col) where the robot can stop in front of ``obj`` and see it."""
    xs, ys = grid.cell_centers()
    distance = _surface_distance(obj, xs, ys)
    ring = standing & (np.abs(distance - config.stop_distance) <= config.tolerance)
    cells = np.argwhere(ring)
    if cells.size == 0:
        return cells
    own = _surface_distance(obj, xs, ys) <= grid.resolution
    return cells[_line_of_sight(grid, grid.data == OCCUPIED, cells, obj.center, own)]


def oracle_time(world: World, config: OracleConfig = OracleConfig()) -> Optional[float]:
    """The oracle's time (s) to all objects, or None if some object cannot be reached."""
    tour = oracle_tour_length(world, config)
    return None if tour is None else tour / config.speed


def oracle_tour_length(world: World, config: OracleConfig = OracleConfig()) -> Optional[float]:
    """The shortest spawn -> one stopping pose per object tour (m), or None if an object is unreachable."""
    if not world.objects:
        return 0.0
    grid, standing = standing_cells(world, config)
    price = np.where(standing, 1.0, np.inf)
    spawn = grid.cell_of(world.robot_pose.x, world.robot_pose.y)
    price[spawn] = 1.0  # the spawn may hug a wall closer than the inscribed radius
    stops = [_sample_ring(stopping_cells(world, obj, grid, standing, config), obj, config.samples)
             for obj in world.objects]
    if any(len(s) == 0 for s in stops):
        return None
    from_spawn = cost_wave(price, config.resolution, spawn)
    all_stops = np.concatenate(stops)
    width = price.shape[1]
    waves = cost_waves(price, config.resolution, all_stops)
    flat = all_stops[:, 0] * width + all_stops[:, 1]
    between = waves[:, flat]  # (S, S): pose to pose
    bounds = np.cumsum([0] + [len(s) for s in stops])
    first = [from_spawn[s[:, 0], s[:, 1]] for s in stops]
    legs = [[between[bounds[i]:bounds[i + 1], bounds[j]:bounds[j + 1]] for j in range(len(stops))]
            for i in range(len(stops))]
    return _shortest_tour(first, legs)


def _sample_ring(cells: np.ndarray, obj: Solid, samples: int) -> np.ndarray:
    """One cell per angular bin around ``obj`` (the first found in each), at most ``samples``."""
    if len(cells) <= samples:
        return cells
    angles = np.arctan2(cells[:, 0] - cells[:, 0].mean(), cells[:, 1] - cells[:, 1].mean())
    bins = np.floor((angles + math.pi) / (2 * math.pi) * samples).astype(int) % samples
    _, first = np.unique(bins, return_index=True)
    return cells[np.sort(first)]


def _shortest_tour(first: Sequence[np.ndarray], legs: Sequence[Sequence[np.ndarray]]) -> Optional[float]:
    """Shortest open tour from a start through one pose of every node (Held-Karp over nodes x poses).

    ``first[i]`` (K_i,) are the costs from the start to node i's poses; ``legs[i][j]`` (K_i, K_j)
    between poses of nodes i and j.
    """
    count = len(first)
    best = {(1 << i, i): np.asarray(first[i], dtype=float) for i in range(count)}
    for mask in range(1, 1 << count):
        for last in range(count):
            here = best.get((mask, last))
            if here is None or not (mask >> last) & 1:
                continue
            for nxt in range(count):
                if (mask >> nxt) & 1:
                    continue
                reach = (here[:, None] + legs[last][nxt]).min(axis=0)
                key = (mask | 1 << nxt, nxt)
                best[key] = reach if key not in best else np.minimum(best[key], reach)
    full = (1 << count) - 1
    length = min(float(best[(full, i)].min()) for i in range(count))
    return length if math.isfinite(length) else None
