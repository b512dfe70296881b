"""Global planning: the cheapest 8-connected path over the costmap (Dijkstra, see gridgraph).

The price of a cell is 1 per metre on free floor, rising with inflated cost so that paths
keep to the middle of corridors; inscribed and lethal cells are closed. Unknown cells are
open at ``unknown_price`` when ``allow_unknown`` (as move_base's planners do). A start in
inscribed space (a robot near a wall) may leave it; a goal in closed space is moved to the
nearest open cell within ``goal_search_radius``, else there is no plan.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np

from minitask5.common.gridgeom import GridGeometry
from minitask5.common.gridgraph import cost_wave, path_back
from minitask5.navigation.costmap import INSCRIBED, LETHAL, NO_INFORMATION


@dataclass(frozen=True)
class PlannerConfig:
    """Prices and search radii of the planner."""

    allow_unknown: bool = True
    unknown_price: float = 2.0  # price per metre through unknown cells
    cost_weight: float = 3.0  # extra price per metre at the highest inflated cost (252)
    goal_search_radius: float = 0.25  # m: how far a closed goal may move to an open cell
    escape_radius: float = 0.3  # m: around the start, inscribed cells are open (at a high price)
    escape_price: float = 20.0


@dataclass
class Plan:
    """A path (N, 2) in the costmap frame (m) and its cost, or None with the reason."""

    path: Optional[np.ndarray]
    cost: float
    reason: str = ""
    goal_used: Optional[Tuple[float, float]] = None


def cell_prices(cost: np.ndarray, config: PlannerConfig) -> np.ndarray:
    """Price per metre of every cell (``inf`` = closed) from costmap values."""
    price = 1.0 + config.cost_weight * cost.astype(float) / 252.0
    price[cost >= INSCRIBED] = np.inf
    price[cost == NO_INFORMATION] = config.unknown_price if config.allow_unknown else np.inf
    return price


def _nearest_open(price: np.ndarray, geometry: GridGeometry, cell: Tuple[int, int], radius: float
                  ) -> Optional[Tuple[int, int]]:
    reach = int(np.ceil(radius / geometry.resolution))
    r0, r1 = max(0, cell[0] - reach), min(geometry.height, cell[0] + reach + 1)
    c0, c1 = max(0, cell[1] - reach), min(geometry.width, cell[1] + reach + 1)
    rows, cols = np.mgrid[r0:r1, c0:c1]
    distance = np.hypot(rows - cell[0], cols - cell[1]) * geometry.resolution
    ok = np.isfinite(price[r0:r1, c0:c1]) & (distance <= radius)
    if not ok.any():
        return None
    best = np.argmin(np.where(ok, distance, np.inf))
    return int(rows.ravel()[best]), int(cols.ravel()[best])


def plan_path(cost: np.ndarray, geometry: GridGeometry, start: Tuple[float, float], goal: Tuple[float, float],
              config: PlannerConfig = PlannerConfig()) -> Plan:
    """The cheapest path from ``start`` to ``goal`` (m, costmap frame) over ``cost`` (uint8, costmap values)."""
    start_cell = geometry.cell_of(*start)
    goal_cell = geometry.cell_of(*goal)
    for name, cell in (("start", start_cell), ("goal", goal_cell)):
        if not geometry.inside(np.array(cell[0]), np.array(cell[1])):
            return Plan(None, np.inf, f"{name} ({start if name == 'start' else goal}) is outside the costmap")
    price = cell_prices(cost, config)
    _open_escape(price, cost, geometry, start_cell, config)
    if cost[start_cell] == LETHAL:
        price[start_cell] = config.escape_price  # a mark under the robot itself must not trap it
    target = goal_cell if np.isfinite(price[goal_cell]) else _nearest_open(
        price, geometry, goal_cell, config.goal_search_radius)
    if target is None:
        return Plan(None, np.inf, "the goal lies in an obstacle, inscribed space or keepout")
    costs = cost_wave(price, geometry.resolution, start_cell, stop_at=target)
    if not np.isfinite(costs[target]):
        return Plan(None, np.inf, "no path: the goal is not connected to the robot")
    cells = path_back(costs, price, geometry.resolution, start_cell, target)
    if cells is None:
        return Plan(None, np.inf, "no path")
    rows, cols = np.array(cells).T
    path = geometry.centers_of(rows, cols)
    path[0] = start
    goal_used = tuple(goal) if target == goal_cell else tuple(path[-1])
    if target == goal_cell:
        path[-1] = goal
    return Plan(path, float(costs[target]), goal_used=(float(goal_used[0]), float(goal_used[1])))


def _open_escape(price: np.ndarray, cost: np.ndarray, geometry: GridGeometry, start: Tuple[int, int],
                 config: PlannerConfig) -> None:
    reach = int(np.ceil(config.escape_radius / geometry.resolution))
    r0, r1 = max(0, start[0] - reach), min(geometry.height, start[0] + reach + 1)
    c0, c1 = max(0, start[1] - reach), min(geometry.width, start[1] + reach + 1)
    window = cost[r0:r1, c0:c1]
    rows, cols = np.mgrid[r0:r1, c0:c1]
    near = np.hypot(rows - start[0], cols - start[1]) * geometry.resolution <= config.escape_radius
    escape = near & (window == INSCRIBED)
    price[r0:r1, c0:c1][escape] = config.escape_price


def polyline_cost(points: np.ndarray, prices: np.ndarray) -> float:
    """Cost of driving along ``points`` (N, 2) m whose cells have ``prices`` (N,) per metre, as the planner's
    edges price them (gridgraph: length x the mean price of its two ends)."""
    lengths = np.linalg.norm(np.diff(points, axis=0), axis=1)
    return float(np.sum(lengths * 0.5 * (prices[:-1] + prices[1:])))


def path_length(path: np.ndarray) -> float:
    """Length (m) of a polyline (N, 2)."""
    return float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1))) if len(path) > 1 else 0.0
