"""Where the explorer goes next: laser frontiers and views of floor the camera has not seen, scored; and the
regions no path reaches.

Kept apart from what the robot knows (explorer/model.py), as explore_lite keeps its frontier search apart
from the move_base client. :class:`TargetSearch` reads the model's grid, coverage, keepout layer and
path, and the reachability explorer/reach.py computes; the camera's targets are in explorer/views.py,
the closed regions and the looks at them in explorer/closed.py. Positions in metres in the global frame,
headings in radians.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING, List, Optional, Tuple

import numpy as np

from minitask5.explorer.closed import ClosedRegions
from minitask5.explorer.reach import approach_cells, reach_costs, reachable_window
from minitask5.explorer.target import Target
from minitask5.explorer.views import CameraTargets
from minitask5.common.geometry import Pose
from minitask5.mapping.blacklist import Blacklist
from minitask5.mapping.frontiers import find_frontiers

if TYPE_CHECKING:
    from minitask5.explorer.model import WorldModel

__all__ = ["Target", "TargetSearch"]

ARRIVAL_HEADING_CELLS = 5  # the heading a robot arrives with is taken over this many cells of its way in


class TargetSearch:
    """Target search and scoring over a :class:`WorldModel`."""

    def __init__(self, model: "WorldModel"):
        self.model = model
        self.views = CameraTargets(model)
        self.closed = ClosedRegions(model)

    def closed_regions(self, pose: Pose, min_gain: float = 1.0) -> List[Target]:
        """Unknown regions seen through gaps no path of the body's passes (see explorer/closed.py)."""
        return self.closed.regions(pose, min_gain)

    def targets(self, pose: Pose, blacklist: Blacklist) -> List[Target]:
        """Laser frontiers and areas the camera has not seen, reachable from ``pose``, best first; none whose
        goal is on ``blacklist``. When none is left: the slivers the camera has not seen, then one look at
        each closed region."""
        reached = self.model.reach.path_costs(pose)
        if reached is None:
            return []
        costs, drivable, roomy = reached
        # goals where the body can turn round: cells that hug a wall only where nothing roomier is near
        goal_costs = np.where(roomy, costs, np.inf)
        found = self._frontier_targets(pose, blacklist, costs, drivable, goal_costs)
        seen, checked = self.model.floor_seen_and_checked()  # checked, for turns: no tile can hide there
        unseen = self.model.unseen_floor(drivable, costs, seen)
        found += self.views.targets(unseen, checked, costs, goal_costs, blacklist, self.model.config.min_unseen_area)
        if not found and self._sweep_due(unseen):
            # nothing larger left: the slivers (behind boxes, at wall feet), looked at from views
            found = self.views.targets(unseen, checked, costs, goal_costs, blacklist,
                                       self.model.config.sweep_min_area, views_only=True)
        if not found:  # the last: a look from near at each region no path reaches
            found = self.closed.looks(pose, costs, drivable, goal_costs, blacklist)
        found.sort(key=lambda t: t.score)
        self.model.last_targets = found
        return found

    def _frontier_targets(self, pose: Pose, blacklist: Blacklist, costs: np.ndarray, drivable: np.ndarray,
                          goal_costs: np.ndarray) -> List[Target]:
        """Laser frontiers, each with a goal on a reachable cell near it (a roomy one where there is one)."""
        geometry = self.model.grid.geometry
        config = self.model.config
        path_costs = reach_costs(costs, drivable, config.robot_radius, geometry.resolution) \
            if config.reachable_targets_only else None
        # a frontier that survived a visit is offered again with a goal away from where that visit ended
        off_blacklist = ~blacklist.mask(geometry, margin_cells=1)  # a cell more: the check below is exact
        goal_costs_off = np.where(off_blacklist, goal_costs, np.inf)
        costs_off = np.where(off_blacklist, costs, np.inf)
        found: List[Target] = []
        for f in find_frontiers(self.model.grid.frontier_free(), self.model.grid.unknown(), geometry, pose[:2],
                                config.frontiers, path_costs=path_costs, blacklist=blacklist,
                                occupied=self.model.grid.occupied()):
            goal = self._drivable_near(f.goal_cell, costs_off, goal_costs_off)  # the frontier cell may hug a wall
            if goal is None and not config.reachable_targets_only:
                goal = geometry.center_of(*f.goal_cell)  # the planner finds a way or fails
            if goal is None or goal in blacklist:  # the blacklist holds goals as sent
                continue  # no cell to stand on near it but those visited or given up: looked at from there
            gx, gy = goal
            yaw = math.atan2(f.centroid[1] - gy, f.centroid[0] - gx) if (gx, gy) != f.centroid \
                else math.atan2(gy - pose[1], gx - pose[0])
            yaw = self._heading_it_can_turn_to(geometry.cell_of(gx, gy), yaw, costs, goal_costs)
            found.append(Target(gx, gy, yaw, "frontier", f.score, f.path_cost, f.gain))
        return found

    def _heading_it_can_turn_to(self, cell: Tuple[int, int], wanted: float, costs: np.ndarray,
                                goal_costs: np.ndarray) -> float:
        """``wanted`` (rad), the heading to a frontier, where the body can turn to it wherever it stops on the
        last ``goal_xy_tolerance`` m to the goal ``cell`` (roomy cells all the way); else the heading it arrives
        with (over the last ARRIVAL_HEADING_CELLS cells at least), so that move_base has no turn to make where
        the body has no room for one: stopped short of the goal, a blocked turn ends in recoveries and an abort."""
        if self.model.config.goal_xy_tolerance <= 0.0:
            return wanted
        resolution = self.model.grid.geometry.resolution
        stretch = int(math.ceil(self.model.config.goal_xy_tolerance / resolution))
        way = approach_cells(costs, cell, max(stretch, ARRIVAL_HEADING_CELLS))
        if not way or all(np.isfinite(goal_costs[c]) for c in [cell] + way[:stretch]):
            return wanted
        (row, col), (from_row, from_col) = cell, way[-1]
        return math.atan2(row - from_row, col - from_col)  # rows grow with y, columns with x

    def _sweep_due(self, unseen: np.ndarray) -> bool:
        """Whether the slivers are to be swept: more than ``sweep_until`` m^2 of the floor a path reaches is
        ``unseen`` by the camera, and slivers of ``sweep_min_area`` are worth a target at all."""
        config = self.model.config
        if not 0.0 < config.sweep_min_area < config.min_unseen_area:
            return False
        return np.count_nonzero(unseen) * self.model.grid.geometry.resolution ** 2 > config.sweep_until

    def _drivable_near(self, cell: Tuple[int, int], costs: np.ndarray, goal_costs: np.ndarray
                       ) -> Optional[Tuple[float, float]]:
        """Centre of the cheapest reachable cell within turn_clearance (+ a cell) of ``cell``: a roomy one
        (``goal_costs`` finite) if there is one, else any; None if no cell there is reachable (``cell`` itself
        may lie in a wall the laser has not mapped whole: no goal for the planner)."""
        geometry = self.model.grid.geometry
        found = reachable_window(cell, int(np.ceil(self.model.config.turn_clearance / geometry.resolution)) + 1,
                                 goal_costs, costs)
        if found is None:
            return None
        window, r0, c0 = found
        row, col = np.unravel_index(int(np.argmin(window)), window.shape)
        return geometry.center_of(r0 + int(row), c0 + int(col))
