"""Where the explorer's body can go on its own grid: the cells its centre may stand on (off walls by
``robot_radius``, off tiles by ``tile_clearance``, less where it has driven) and path costs to them from the
robot, as the navigator's planner would find them. Positions in metres in the global frame."""
from __future__ import annotations

from typing import TYPE_CHECKING, List, Optional, Tuple

import cv2
import numpy as np

from minitask5.driven import clear_of_tiles, driven_mask
from minitask5.common.geometry import Pose
from minitask5.common.gridgraph import cost_wave

if TYPE_CHECKING:
    from minitask5.explorer.model import WorldModel


class Reachability:
    """Drivable cells and path costs over a :class:`WorldModel`'s grid, keepout layer and path."""

    def __init__(self, model: "WorldModel"):
        self.model = model

    def drivable(self) -> np.ndarray:
        """Free cells the planner would accept for the robot's centre: off obstacles by robot_radius, off
        tiles by tile_clearance, or less where the robot has driven (bool grid)."""
        return self.clear_of_obstacles((self.model.config.robot_radius, self.model.config.tile_clearance))[0]

    def clear_of_obstacles(self, *radii: Tuple[float, float]) -> List[np.ndarray]:
        """For each (obstacle, tile) radius pair (m): free cells at least that far from obstacles and from
        tiles (DRIVEN_TILE_CLEARANCE from tiles on cells the robot's centre has been on).

        The two distance transforms (obstacles, tiles) are computed once for all the radii.
        """
        res = self.model.grid.geometry.resolution
        free = self.model.grid.free()
        masks = [free.copy() for _ in radii]
        tiles = self.model.keepout.mask()
        if tiles.any():
            tile_distance = cv2.distanceTransform((~tiles).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
            tile_distance = tile_distance * res  # to tile cell centres, as the navigator's costmap
            driven = driven_mask(self.model.grid.geometry, self.model.path)  # where it drove in, it can drive out
            masks = [mask & clear_of_tiles(tile_distance, driven, tile_radius)
                     for mask, (_, tile_radius) in zip(masks, radii)]
        occupied = self.model.grid.occupied()
        if not occupied.any():
            return masks
        distance = cv2.distanceTransform((~occupied).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
        clearance = distance * res - res / 2.0
        return [mask & (clearance > radius) for mask, (radius, _) in zip(masks, radii)]

    def path_costs(self, pose: Pose) -> Optional[Tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """(costs, drivable, roomy): path cost (m) from ``pose`` to each cell over the drivable cells (inf:
        no way), and the drivable and roomy masks; None when ``pose`` is off the grid."""
        geometry = self.model.grid.geometry
        cfg = self.model.config
        drivable, roomy = self.clear_of_obstacles((cfg.robot_radius, cfg.tile_clearance),
                                                  (cfg.turn_clearance, cfg.keepout_radius))
        start = geometry.cell_of(pose[0], pose[1])
        if not geometry.inside(np.array(start[0]), np.array(start[1])):
            return None
        price = np.where(drivable, 1.0, np.inf)
        self._open_escape(price, start)
        costs = cost_wave(price, geometry.resolution, start)
        return costs, drivable, roomy

    def _open_escape(self, price: np.ndarray, start: Tuple[int, int], radius: float = 0.3) -> None:
        """Let the wave leave the robot's surroundings when the robot stands in the planner's margin
        (next to a wall or a tile): free cells within ``radius`` open at a high price. The radius is the
        navigator's escape radius: a wider one would call a strip just beyond it passable, which the
        navigator then cannot plan through."""
        geometry = self.model.grid.geometry
        reach = int(np.ceil(radius / geometry.resolution))
        r0, r1 = max(0, start[0] - reach), min(geometry.height, start[0] + reach + 1)
        c0, c1 = max(0, start[1] - reach), min(geometry.width, start[1] + reach + 1)
        rows, cols = np.mgrid[r0:r1, c0:c1]
        near = np.hypot(rows - start[0], cols - start[1]) * geometry.resolution <= radius
        grid, window_cells = self.model.grid, (slice(r0, r1), slice(c0, c1))
        passable = near & (grid.free() | ~grid.observed)[window_cells] & ~self.model.keepout.mask()[window_cells]
        window = price[r0:r1, c0:c1]
        window[passable & ~np.isfinite(window)] = 20.0
        price[start] = 1.0


def reach_costs(costs: np.ndarray, drivable: np.ndarray, robot_radius: float, resolution: float) -> np.ndarray:
    """Path cost (m) to each cell: cells next to walls, where a frontier lies, take the cost of the cheapest
    drivable cell within ``robot_radius`` (m) of them; ``resolution`` in m per cell."""
    reach = costs.copy()
    finite = np.isfinite(costs)
    if finite.any():
        big = np.where(finite, costs, 1e9).astype(np.float32)
        side = 2 * int(round(robot_radius / resolution)) + 1
        reach = cv2.erode(big, np.ones((side, side), np.uint8)).astype(float)
        reach[reach >= 1e9] = np.inf
    return reach


def approach_cells(costs: np.ndarray, cell: Tuple[int, int], count: int) -> List[Tuple[int, int]]:
    """Up to ``count`` cells back from ``cell`` along the cheapest way there (steepest descent of the path
    ``costs``, 8 neighbours): where a robot driving to ``cell`` comes from, nearest first; fewer where the
    way begins (the robot's cell) or ``cell`` is not reached."""
    height, width = costs.shape
    way: List[Tuple[int, int]] = []
    row, col = cell
    if not np.isfinite(costs[row, col]):
        return way
    for _ in range(count):
        r0, r1, c0, c1 = max(0, row - 1), min(height, row + 2), max(0, col - 1), min(width, col + 2)
        window = costs[r0:r1, c0:c1]
        best = int(np.argmin(window))
        if not window.flat[best] < costs[row, col]:
            break
        row, col = r0 + best // window.shape[1], c0 + best % window.shape[1]
        way.append((row, col))
    return way


def reachable_window(cell: Tuple[int, int], reach: int, goal_costs: np.ndarray, costs: np.ndarray
                     ) -> Optional[Tuple[np.ndarray, int, int]]:
    """(window, first row, first col) of the square of half-side ``reach`` cells round ``cell``: of
    ``goal_costs`` (the roomy cells' path costs) where one of them is reachable, else of ``costs``; None if no
    cell there is reachable."""
    r0, r1 = max(0, cell[0] - reach), min(costs.shape[0], cell[0] + reach + 1)
    c0, c1 = max(0, cell[1] - reach), min(costs.shape[1], cell[1] + reach + 1)
    for grid in (goal_costs, costs):
        window = grid[r0:r1, c0:c1]
        if np.isfinite(window).any():
            return window, r0, c0
    return None
