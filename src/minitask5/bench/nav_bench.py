"""Planning time of the navigator's planner on long paths, against a pure-Python A* baseline.

The long case is a 21 m x 21 m serpentine (three long walls) on a 0.05 m grid, with the
start and goal in opposite corners: the path is well over 20 m. The baseline is a textbook
heapq A* with an octile heuristic over the same cell prices, timed in the same run.
"""
from __future__ import annotations

import heapq
import math
import time
from typing import Dict, List, Tuple

import numpy as np

from minitask5.common.gridgeom import GridGeometry
from minitask5.maps import rasterize_tiles, rasterize_world
from minitask5.navigation.costmap import Costmap
from minitask5.navigation.planner import PlannerConfig, cell_prices, path_length, plan_path
from minitask5.world import World, open_world, parse_world


def serpentine_world(size: float = 21.0) -> World:
    """A square hall with three walls that leave gaps at alternate ends."""
    h = size / 2.0
    walls = [{"center": [0, h], "size": [size, 0.1]}, {"center": [0, -h], "size": [size, 0.1]},
             {"center": [h, 0], "size": [size, 0.1], "yaw": math.pi / 2},
             {"center": [-h, 0], "size": [size, 0.1], "yaw": math.pi / 2}]
    for i, x in enumerate((-h / 2, 0.0, h / 2)):
        y = 1.0 if i % 2 == 0 else -1.0
        walls.append({"center": [x, y], "size": [size - 2.0, 0.1], "yaw": math.pi / 2})
    return parse_world({"name": "serpentine", "robot": {"pose": [-h + 0.5, -h + 0.5, 0.0]}, "walls": walls})


def costmap_for(world: World, resolution: float = 0.05) -> Costmap:
    grid = rasterize_world(world, resolution)
    tiles = rasterize_tiles(world, resolution)
    costmap = Costmap()
    costmap.set_static(grid.data, GridGeometry(resolution, grid.origin[0], grid.origin[1], grid.width, grid.height))
    costmap.set_keepout(tiles.data, GridGeometry(resolution, tiles.origin[0], tiles.origin[1], tiles.width,
                                                 tiles.height))
    return costmap


def astar_python(price: np.ndarray, start: Tuple[int, int], goal: Tuple[int, int], resolution: float) -> float:
    """Cost of the cheapest path by plain heapq A* (octile heuristic), as a baseline."""
    height, width = price.shape
    best = {start: 0.0}
    frontier: List[Tuple[float, float, Tuple[int, int]]] = [(0.0, 0.0, start)]
    steps = [(dr, dc, math.hypot(dr, dc)) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if dr or dc]
    while frontier:
        _, cost, cell = heapq.heappop(frontier)
        if cell == goal:
            return cost
        if cost > best.get(cell, math.inf):
            continue
        r, c = cell
        for dr, dc, length in steps:
            nr, nc = r + dr, c + dc
            if 0 <= nr < height and 0 <= nc < width and price[nr, nc] != math.inf:
                new = cost + length * resolution * 0.5 * (price[r, c] + price[nr, nc])
                if new < best.get((nr, nc), math.inf):
                    best[(nr, nc)] = new
                    dy, dx = abs(goal[0] - nr), abs(goal[1] - nc)
                    heuristic = resolution * (max(dx, dy) + (math.sqrt(2) - 1) * min(dx, dy))
                    heapq.heappush(frontier, (new + heuristic, new, (nr, nc)))
    return math.inf


def plan_timing(costmap: Costmap, start: Tuple[float, float], goal: Tuple[float, float], repeats: int = 5
                ) -> Dict[str, float]:
    """Milliseconds per plan (first, with the graph built; then the median), the path length, the baseline."""
    assert costmap.geometry is not None
    cost = costmap.costs()
    t0 = time.perf_counter()
    plan = plan_path(cost, costmap.geometry, start, goal)
    first_ms = 1000 * (time.perf_counter() - t0)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        plan_path(cost, costmap.geometry, start, goal)
        times.append(1000 * (time.perf_counter() - t0))
    price = cell_prices(cost, PlannerConfig())
    t0 = time.perf_counter()
    baseline_cost = astar_python(price, costmap.geometry.cell_of(*start), costmap.geometry.cell_of(*goal),
                                 costmap.geometry.resolution)
    baseline_ms = 1000 * (time.perf_counter() - t0)
    assert plan.path is not None, plan.reason
    return {"cells": costmap.geometry.width * costmap.geometry.height, "length_m": path_length(plan.path),
            "first_ms": first_ms, "median_ms": float(np.median(times)), "baseline_ms": baseline_ms,
            "cost_ratio": plan.cost / baseline_cost}


def cases() -> List[Tuple[str, Costmap, Tuple[float, float], Tuple[float, float]]]:
    hall = serpentine_world()
    training = open_world("comp4034_training")
    return [("serpentine 21 m x 21 m", costmap_for(hall), (-10.0, -10.0), (10.0, 10.0)),
            ("training world, spawn to top room", costmap_for(training), (-1.5, 4.2), (1.2, 2.2)),
            ("training world, bottom right to top room", costmap_for(training), (5.3, -2.5), (1.2, 2.2))]
