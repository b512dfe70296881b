"""Regions no path of the body reaches (a room seen through a gap narrower than the body), and one look at each
from as near as the robot gets before the search ends. Positions in metres in the global frame, headings in
radians."""
from __future__ import annotations

import math
from typing import TYPE_CHECKING, List, Optional, Tuple

import cv2
import numpy as np

from minitask5.explorer.reach import reach_costs, reachable_window
from minitask5.explorer.target import Target
from minitask5.common.geometry import Pose
from minitask5.mapping.blacklist import Blacklist
from minitask5.mapping.frontiers import Frontier, find_frontiers

if TYPE_CHECKING:
    from minitask5.explorer.model import WorldModel

NEAR_FLOOR = 0.15  # m: a closed region's frontier has open floor this near its middle
CLOSED_FLOOR = 0.05  # m^2: and that floor, connected, is at least this large (20 cells; a sliver is a few)
LOOK_REACH = 1.5  # m: a look at a closed region is from a reachable cell at most this far from its frontier


class ClosedRegions:
    """Closed regions over a :class:`WorldModel`."""

    def __init__(self, model: "WorldModel"):
        self.model = model

    def regions(self, pose: Pose, min_gain: float = 1.0) -> List[Target]:
        """Frontiers with at least ``min_gain`` m^2 of unknown floor in sight whose middle no path from ``pose``
        reaches (a room seen through a gap narrower than the body): kind "closed", at the frontier's centroid. Only
        those beside open floor that no path reaches either count: a piece of at least ``CLOSED_FLOOR`` m^2 of
        cells the body's centre could stand on, not connected to the robot, within ``NEAR_FLOOR`` m of the
        frontier's middle, joined to the robot's floor by free cells. A frontier along a wall the laser has not
        fully mapped, next to the floor the robot drives on, is no room; nor is the sliver between a box and the
        wall behind it, nor floor beyond a solid wall."""
        reached = self.model.reach.path_costs(pose)
        if reached is None:
            return []
        costs, drivable, _ = reached
        return [Target(f.centroid[0], f.centroid[1], 0.0, "closed", f.score, math.inf, f.gain)
                for f in self.frontiers(pose, costs, drivable, min_gain)]

    def frontiers(self, pose: Pose, costs: np.ndarray, drivable: np.ndarray, min_gain: float) -> List[Frontier]:
        """The frontiers of :meth:`closed_regions`, given the path ``costs`` (m) and ``drivable`` mask."""
        grid = self.model.grid
        free, unknown, occupied = grid.frontier_free(), grid.unknown(), grid.occupied()
        reach = reach_costs(costs, drivable, self.model.config.robot_radius, grid.geometry.resolution)
        # the middle of the frontier (its goal cell when no path costs are given) is out of reach: a frontier
        # through a slit has cells at its mouth that a path reaches, but not the room beyond
        closed = [f for f in find_frontiers(free, unknown, grid.geometry, pose[:2], self.model.config.frontiers,
                                            occupied=occupied)
                  if not np.isfinite(reach[f.goal_cell]) and f.gain >= min_gain]
        if not closed:
            return []
        count, labels, stats, _ = cv2.connectedComponentsWithStats(
            (drivable & ~np.isfinite(costs)).astype(np.uint8), connectivity=8)
        big = np.zeros(count, dtype=bool)
        big[1:] = stats[1:, cv2.CC_STAT_AREA] * grid.geometry.resolution ** 2 >= CLOSED_FLOOR
        big &= self._joined_by_free_floor(labels, count, costs)
        return [f for f in closed if self._near(big[labels], f.goal_cell)]

    def _joined_by_free_floor(self, labels: np.ndarray, count: int, costs: np.ndarray) -> np.ndarray:
        """For each piece of ``labels`` (``count`` labels, 0 none): whether free cells, 4-connected, join it to the
        floor a path reaches (``costs`` finite). A room behind a slit is joined through the slit; floor behind a
        solid wall is not: it was cleared by beams with no return (a dark or shiny wall, the LDS-01's zeros)
        that passed where the wall was not mapped yet, and there is no room there."""
        free = self.model.grid.free()
        _, floor = cv2.connectedComponents(free.astype(np.uint8), connectivity=4)
        reached = np.unique(floor[np.isfinite(costs) & free])
        pieces = labels > 0
        joined = np.zeros(count, dtype=bool)
        joined[np.unique(labels[pieces][np.isin(floor[pieces], reached[reached > 0])])] = True
        return joined

    def looks(self, pose: Pose, costs: np.ndarray, drivable: np.ndarray, goal_costs: np.ndarray,
              blacklist: Blacklist) -> List[Target]:
        """One look at each closed region before the search ends: a goal on the reachable cell nearest the
        frontier's middle (within ``LOOK_REACH``; a roomy one where there is one), facing the frontier, one
        try only. A wall seen only at grazing angles from afar leaves gaps that look like a way into a room;
        seen from near, they close (or the way in opens). The goal is chosen as if nothing were on
        ``blacklist``, and dropped when it is on it: one look, not one from each cell further off."""
        looks: List[Target] = []
        for f in self.frontiers(pose, costs, drivable, min_gain=1.0):
            goal = self._nearest_reachable(f.goal_cell, goal_costs, costs)
            if goal is None or goal[:2] in blacklist:
                continue
            gx, gy, path = goal
            yaw = math.atan2(f.centroid[1] - gy, f.centroid[0] - gx)
            looks.append(Target(gx, gy, yaw, "look", path, path, f.gain, f.centroid, one_try=True))
        return looks

    def _nearest_reachable(self, cell: Tuple[int, int], goal_costs: np.ndarray, costs: np.ndarray
                           ) -> Optional[Tuple[float, float, float]]:
        """(x, y, path cost) of the reachable cell nearest ``cell`` within ``LOOK_REACH``, a roomy one
        (``goal_costs`` finite) where there is one; None if none."""
        geometry = self.model.grid.geometry
        found = reachable_window(cell, int(np.ceil(LOOK_REACH / geometry.resolution)), goal_costs, costs)
        if found is None:
            return None
        window, r0, c0 = found
        rows, cols = np.nonzero(np.isfinite(window))
        distance = np.hypot(rows + r0 - cell[0], cols + c0 - cell[1]) * geometry.resolution
        pick = int(np.argmin(distance))
        if distance[pick] > LOOK_REACH:
            return None
        row, col = r0 + int(rows[pick]), c0 + int(cols[pick])
        return (*geometry.center_of(row, col), float(costs[row, col]))

    def _near(self, mask: np.ndarray, cell: Tuple[int, int], radius: float = NEAR_FLOOR) -> bool:
        """Whether ``mask`` holds a cell within the square of half-side ``radius`` m round ``cell``."""
        g = self.model.grid.geometry
        reach = int(round(radius / g.resolution))
        return bool(mask[max(0, cell[0] - reach):cell[0] + reach + 1, max(0, cell[1] - reach):cell[1] + reach + 1]
                    .any())
