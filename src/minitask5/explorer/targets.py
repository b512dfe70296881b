"""Where the explorer goes next: laser frontiers and views of floor the camera has not seen, scored; and the
regions no path reaches.

Kept apart from what the robot knows (explorer/model.py), as explore_lite keeps its frontier search apart
from the move_base client. :class:`TargetSearch` reads the model's grid, coverage, keepout layer and
path, and the reachability it computes (``_path_costs``). Positions in metres in the global frame,
headings in radians.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, List, Optional, Tuple

import cv2
import numpy as np

from minitask5.geometry import Pose
from minitask5.mapping.blacklist import Blacklist
from minitask5.mapping.coverage import cells_in_sight
from minitask5.mapping.frontiers import find_frontiers
from minitask5.navigation.escape import TURN_RADIUS
from minitask5.robot import WAFFLE

if TYPE_CHECKING:
    from minitask5.explorer.model import WorldModel

NEAR_FLOOR = 0.15  # m: a closed region's frontier has open floor this near its middle
CLOSED_FLOOR = 0.05  # m^2: and that floor, connected, is at least this large (20 cells; a sliver is a few)
VIEW_DISTANCE = 1.5  # m: how far from an unseen area its goal may be, looking at it
VIEW_CANDIDATES = 16  # goal cells of an area whose view of it is measured, spread from near to far
VIEW_NEAREST = 4  # and the cheapest few
VIEW_RAYS = 24  # rays across the camera's field of view when a goal's view is measured


@dataclass(frozen=True)
class Target:
    """Somewhere worth driving to: goal (m) and heading (rad), what it is, its score (lower is better)."""

    x: float
    y: float
    yaw: float
    kind: str  # "frontier" (laser), "unseen" (camera), "sliver" (camera, the end sweep) or "look" (at a closed region)
    score: float
    path_m: float = math.inf  # path length from the robot on the explorer's grid (m)
    gain_m2: float = 0.0  # what a visit may reveal: unknown area near a frontier, unseen area of a camera target
    look_at: Optional[Tuple[float, float]] = None  # m: the middle of the unseen area a camera target's goal views
    one_try: bool = False  # given up for good at its first failure (slivers, looks: not worth a retry)


class TargetSearch:
    """Target search and scoring over a :class:`WorldModel`."""

    def __init__(self, model: "WorldModel"):
        self.model = model

    def closed_regions(self, pose: Pose, min_gain: float = 1.0) -> List[Target]:
        """Frontiers with at least ``min_gain`` m^2 of unknown floor in sight whose middle no path from ``pose``
        reaches (a room seen through a gap narrower than the body): kind "closed", at the frontier's centroid. Only
        those beside open floor that no path reaches either count: a piece of at least ``CLOSED_FLOOR`` m^2 of
        cells the body's centre could stand on, not connected to the robot, within ``NEAR_FLOOR`` m of the
        frontier's middle. A frontier along a wall the laser has not fully mapped, next to the floor the robot
        drives on, is no room; nor is the sliver between a box and the wall behind it."""
        reached = self.model._path_costs(pose)
        if reached is None:
            return []
        costs, drivable, _ = reached
        return [Target(f.centroid[0], f.centroid[1], 0.0, "closed", f.score, math.inf, f.gain)
                for f in self._closed_frontiers(pose, costs, drivable, min_gain)]

    def _closed_frontiers(self, pose: Pose, costs: np.ndarray, drivable: np.ndarray, min_gain: float) -> List:
        """The frontiers of :meth:`closed_regions`, given the path ``costs`` (m) and ``drivable`` mask."""
        grid = self.model.grid
        free, unknown, occupied = grid.frontier_free(), grid.unknown(), grid.occupied()
        reach = self._reach(costs, drivable)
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
        return [f for f in closed if self._near(big[labels], f.goal_cell)]

    def _looks_at_closed(self, pose: Pose, costs: np.ndarray, drivable: np.ndarray, goal_costs: np.ndarray,
                         blacklist: Blacklist) -> List[Target]:
        """One look at each closed region before the search ends: a goal on the reachable cell nearest the
        frontier's middle (within ``VIEW_DISTANCE``; a roomy one where there is one), facing the frontier, one
        try only. A wall seen only at grazing angles from afar leaves gaps that look like a way into a room;
        seen from near, they close (or the way in opens). The goal is chosen as if nothing were on
        ``blacklist``, and dropped when it is on it: one look, not one from each cell further off."""
        looks: List[Target] = []
        for f in self._closed_frontiers(pose, costs, drivable, min_gain=1.0):
            goal = self._nearest_reachable(f.goal_cell, goal_costs, costs)
            if goal is None or goal[:2] in blacklist:
                continue
            gx, gy, path = goal
            yaw = math.atan2(f.centroid[1] - gy, f.centroid[0] - gx)
            looks.append(Target(gx, gy, yaw, "look", path, path, f.gain, f.centroid, one_try=True))
        return looks

    def _nearest_reachable(self, cell: Tuple[int, int], goal_costs: np.ndarray, costs: np.ndarray
                           ) -> Optional[Tuple[float, float, float]]:
        """(x, y, path cost) of the reachable cell nearest ``cell`` within ``VIEW_DISTANCE``, a roomy one
        (``goal_costs`` finite) where there is one; None if none."""
        geometry = self.model.grid.geometry
        reach = int(np.ceil(VIEW_DISTANCE / geometry.resolution))
        r0, r1 = max(0, cell[0] - reach), min(geometry.height, cell[0] + reach + 1)
        c0, c1 = max(0, cell[1] - reach), min(geometry.width, cell[1] + reach + 1)
        window = goal_costs[r0:r1, c0:c1]
        if not np.isfinite(window).any():
            window = costs[r0:r1, c0:c1]
        rows, cols = np.nonzero(np.isfinite(window))
        if rows.size == 0:
            return None
        distance = np.hypot(rows + r0 - cell[0], cols + c0 - cell[1]) * geometry.resolution
        pick = int(np.argmin(distance))
        if distance[pick] > VIEW_DISTANCE:
            return None
        row, col = r0 + int(rows[pick]), c0 + int(cols[pick])
        return (*geometry.center_of(row, col), float(costs[row, col]))

    def _near(self, mask: np.ndarray, cell: Tuple[int, int], radius: float = NEAR_FLOOR) -> bool:
        """Whether ``mask`` holds a cell within the square of half-side ``radius`` m round ``cell``."""
        g = self.model.grid.geometry
        reach = int(round(radius / g.resolution))
        return bool(mask[max(0, cell[0] - reach):cell[0] + reach + 1, max(0, cell[1] - reach):cell[1] + reach + 1]
                    .any())

    def targets(self, pose: Pose, blacklist: Blacklist) -> List[Target]:
        """Laser frontiers and areas the camera has not seen, reachable from ``pose``, best first; none whose
        goal is on ``blacklist``."""
        geometry = self.model.grid.geometry
        reached = self.model._path_costs(pose)
        if reached is None:
            return []
        costs, drivable, roomy = reached
        # goals where the body can turn round: cells that hug a wall only where nothing roomier is near
        goal_costs = np.where(roomy, costs, np.inf)
        free, unknown = self.model.grid.frontier_free(), self.model.grid.unknown()
        found: List[Target] = []
        path_costs = self._reach(costs, drivable) if self.model.config.reachable_targets_only else None
        # a frontier that survived a visit is offered again with a goal away from where that visit ended
        off_blacklist = ~blacklist.mask(geometry, margin_cells=1)  # a cell more: the check below is exact
        goal_costs_off = np.where(off_blacklist, goal_costs, np.inf)
        costs_off = np.where(off_blacklist, costs, np.inf)
        for f in find_frontiers(free, unknown, geometry, pose[:2], self.model.config.frontiers, path_costs=path_costs,
                                blacklist=blacklist, occupied=self.model.grid.occupied()):
            goal = self._drivable_near(f.goal_cell, costs_off, goal_costs_off)  # the frontier cell may hug a wall
            if goal is None and not self.model.config.reachable_targets_only:
                goal = geometry.center_of(*f.goal_cell)  # the planner finds a way or fails
            if goal is None or goal in blacklist:  # the blacklist holds goals as sent
                continue  # no cell to stand on near it but those visited or given up: looked at from there
            gx, gy = goal
            yaw = math.atan2(f.centroid[1] - gy, f.centroid[0] - gx) if (gx, gy) != f.centroid \
                else math.atan2(gy - pose[1], gx - pose[0])
            found.append(Target(gx, gy, yaw, "frontier", f.score, f.path_cost, f.gain))
        checked = self.model.floor_checked()
        unseen = self.model.unseen_floor(drivable, costs, checked)
        found += self._unseen_targets(unseen, checked, costs, goal_costs, blacklist,
                                      self.model.config.min_unseen_area)
        if not found and self._sweep_due(unseen):
            # nothing larger left: the slivers (behind boxes, at wall feet), looked at from views
            found = self._unseen_targets(unseen, checked, costs, goal_costs, blacklist,
                                         self.model.config.sweep_min_area, views_only=True)
        if not found:  # the last: a look from near at each region no path reaches
            found = self._looks_at_closed(pose, costs, drivable, goal_costs, blacklist)
        found.sort(key=lambda t: t.score)
        self.model.last_targets = found
        return found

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
        reach = int(np.ceil(self.model.config.turn_clearance / geometry.resolution)) + 1
        r0, r1 = max(0, cell[0] - reach), min(geometry.height, cell[0] + reach + 1)
        c0, c1 = max(0, cell[1] - reach), min(geometry.width, cell[1] + reach + 1)
        window = goal_costs[r0:r1, c0:c1]
        if not np.isfinite(window).any():
            window = costs[r0:r1, c0:c1]
        if not np.isfinite(window).any():
            return None
        row, col = np.unravel_index(int(np.argmin(window)), window.shape)
        return geometry.center_of(r0 + int(row), c0 + int(col))

    def _reach(self, costs: np.ndarray, drivable: np.ndarray) -> np.ndarray:
        """Path cost to each cell: frontier cells next to walls take the cost of the nearest drivable cell."""
        reach = costs.copy()
        finite = np.isfinite(costs)
        if finite.any():
            big = np.where(finite, costs, 1e9).astype(np.float32)
            side = 2 * int(round(self.model.config.robot_radius / self.model.grid.geometry.resolution)) + 1
            reach = cv2.erode(big, np.ones((side, side), np.uint8)).astype(float)
            reach[reach >= 1e9] = np.inf
        return reach

    def _unseen_targets(self, unseen: np.ndarray, checked: np.ndarray, costs: np.ndarray, goal_costs: np.ndarray,
                        blacklist: Blacklist, min_area: float, views_only: bool = False) -> List[Target]:
        """Areas of at least ``min_area`` m^2 of ``unseen`` cells (drivable, reachable, not ``checked`` by the
        camera), as targets facing into them.

        Areas larger than ``unseen_chunk`` squared are cut into squares of that side, each a target of its
        own: with a prebuilt map the whole floor is one unseen area, and one target for it (reached at
        once, at the robot's own cell) ended the mission. Each target's goal is a view of it (see
        ``_view_goal``) or, where no cell gives one, its cheapest reachable cell (a roomy one where there
        is one) that is not near a goal already given up. ``views_only`` (the end sweep of slivers): only
        targets with a view that takes in ``min_area`` of the area; driving into a sliver behind a box is how
        a body gets wedged.
        """
        geometry = self.model.grid.geometry
        res = geometry.resolution
        labels, count = self._unseen_areas(unseen)
        allowed = ~blacklist.mask(geometry)
        min_cells = min_area / res ** 2
        viewable = np.where(allowed & self._turn_safe(checked), goal_costs, np.inf)
        cells_of = _cells_by_label(labels, count)
        out: List[Target] = []
        for label in range(1, count):
            rows, cols = cells_of[label]
            if rows.size < min_cells:
                continue
            cx = geometry.origin_x + (cols.mean() + 0.5) * res
            cy = geometry.origin_y + (rows.mean() + 0.5) * res
            goal = self._view_goal(rows, cols, (cx, cy), viewable, min_area if views_only else 0.0)
            if goal is None and not views_only:
                goal = self._inside_goal(rows, cols, allowed, costs, goal_costs)
            if goal is None:
                continue
            gx, gy, path = goal
            if views_only and path > self.model.config.sweep_reach:
                continue  # a sliver far off is not worth the drive (an end sweep across the arena ran past 600 s)
            area = rows.size * res ** 2
            score = path - self.model.config.frontiers.gain_weight * area
            yaw = math.atan2(cy - gy, cx - gx) if math.hypot(cx - gx, cy - gy) > res else 0.0
            out.append(Target(gx, gy, yaw, "sliver" if views_only else "unseen", score, path, area, (cx, cy),
                              one_try=views_only))
        return out

    def _inside_goal(self, rows: np.ndarray, cols: np.ndarray, allowed: np.ndarray, costs: np.ndarray,
                     goal_costs: np.ndarray) -> Optional[Tuple[float, float, float]]:
        """(x, y, path cost) of the area's cheapest allowed cell, a roomy one where there is one; None if none."""
        free_to_try = allowed[rows, cols]
        if not free_to_try.any():
            return None
        rows_ok, cols_ok = rows[free_to_try], cols[free_to_try]
        roomy = goal_costs[rows_ok, cols_ok]
        pick = int(np.argmin(roomy)) if np.isfinite(roomy).any() else int(np.argmin(costs[rows_ok, cols_ok]))
        gx, gy = self.model.grid.geometry.center_of(int(rows_ok[pick]), int(cols_ok[pick]))
        return gx, gy, float(costs[rows_ok[pick], cols_ok[pick]])

    def _view_goal(self, rows: np.ndarray, cols: np.ndarray, centre: Tuple[float, float], viewable: np.ndarray,
                   min_in_view: float = 0.0) -> Optional[Tuple[float, float, float]]:
        """(x, y, path cost) of a cell from which the camera, facing ``centre``, sees the unseen area of cells
        (``rows``, ``cols``), chosen as ``path - gain_weight x area in view`` among the candidates of
        ``_view_candidates``; None if none sees more than ``min_in_view`` m^2 of it.

        A viewable cell (``viewable``: path costs, m; inf elsewhere) is one where the body can turn on floor
        the camera has seen: driving into floor the camera has not seen, and turning there, is how a tile
        beside it gets under the body."""
        geometry = self.model.grid.geometry
        where = np.zeros(geometry.shape, dtype=bool)
        where[rows, cols] = True
        occupied = self.model.grid.occupied()
        best: Optional[Tuple[float, float, float]] = None
        best_score = math.inf
        for row, col, path in self._view_candidates(rows, cols, viewable):
            x, y = geometry.center_of(row, col)
            in_view = self._in_view_m2(occupied, where, x, y, math.atan2(centre[1] - y, centre[0] - x))
            score = path - self.model.config.frontiers.gain_weight * in_view
            if in_view > min_in_view and score < best_score:
                best, best_score = (x, y, path), score
        return best

    def _view_candidates(self, rows: np.ndarray, cols: np.ndarray, viewable: np.ndarray
                         ) -> List[Tuple[int, int, float]]:
        """(row, col, path cost) of ``viewable`` cells within ``VIEW_DISTANCE`` of the area's cells, and no
        nearer than the image's bottom edge reaches (a sliver there would stay unseen): the
        ``VIEW_NEAREST`` cheapest and ``VIEW_CANDIDATES`` spread from the cheapest to the dearest (a view from
        farther back takes in more)."""
        geometry = self.model.grid.geometry
        res = geometry.resolution
        reach = int(np.ceil(VIEW_DISTANCE / res))
        r0, r1 = max(0, int(rows.min()) - reach), min(geometry.height, int(rows.max()) + reach + 1)
        c0, c1 = max(0, int(cols.min()) - reach), min(geometry.width, int(cols.max()) + reach + 1)
        area = np.zeros((r1 - r0, c1 - c0), dtype=bool)
        area[rows - r0, cols - c0] = True
        distance = cv2.distanceTransform((~area).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE) * res
        nearest = self.model.near_floor + WAFFLE.camera_xyz[0] + res / 2.0
        window = np.where((distance <= VIEW_DISTANCE) & (distance >= nearest), viewable[r0:r1, c0:c1], np.inf)
        order = np.argsort(window, axis=None)[:int(np.count_nonzero(np.isfinite(window)))]
        spread = np.linspace(0, len(order) - 1, VIEW_CANDIDATES).astype(int) if len(order) else order
        order = order[np.unique(np.concatenate([np.arange(min(len(order), VIEW_NEAREST)), spread]))]
        width = window.shape[1]
        return [(r0 + int(flat) // width, c0 + int(flat) % width, float(window.flat[flat])) for flat in order]

    def _in_view_m2(self, occupied: np.ndarray, where: np.ndarray, x: float, y: float, yaw: float) -> float:
        """Area (m^2) of the ``where`` cells the camera would see from (x, y) facing ``yaw`` (m, rad, map)."""
        cfg, res = self.model.config.coverage, self.model.grid.geometry.resolution
        offsets = np.linspace(-cfg.hfov / 2, cfg.hfov / 2, VIEW_RAYS)
        return cells_in_sight(occupied, self.model.grid.geometry, x, y, yaw + offsets, cfg.max_range, res * 0.5, where,
                              self.model.near_floor / np.cos(offsets)).size * res ** 2

    def _turn_safe(self, checked: np.ndarray) -> np.ndarray:
        """Cells (bool grid) where the body can turn on the spot over ``checked`` floor or walls only: nothing
        else within ``TURN_RADIUS`` (+ half a cell) of the centre."""
        hazard = ~checked & ~self.model.grid.occupied()
        if not hazard.any():
            return np.ones(hazard.shape, dtype=bool)
        res = self.model.grid.geometry.resolution
        distance = cv2.distanceTransform((~hazard).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE) * res
        return distance > TURN_RADIUS + res / 2.0

    def _unseen_areas(self, unseen: np.ndarray) -> Tuple[np.ndarray, int]:
        """Labels (int32 grid, 0 none) of unseen areas, large ones cut into unseen_chunk squares.

        Pieces less than ``unseen_join`` apart are one area: strips behind furniture and corners, each
        under ``min_unseen_area``, add up to square metres that one view may take in."""
        count, labels = self._joined_pieces(unseen)
        side = max(1, int(round(self.model.config.unseen_chunk / self.model.grid.geometry.resolution)))
        rows, cols = np.nonzero(labels)
        if rows.size == 0:
            return labels, count
        sizes = np.bincount(labels[rows, cols], minlength=count)
        large = sizes[labels[rows, cols]] > side * side
        if not large.any():
            return labels, count
        squares = (rows // side) * (labels.shape[1] // side + 1) + cols // side
        key = np.where(large, labels[rows, cols].astype(np.int64) * (squares.max() + 1) + squares,
                       -labels[rows, cols].astype(np.int64))
        _, relabelled = np.unique(key, return_inverse=True)
        out = np.zeros_like(labels)
        out[rows, cols] = relabelled + 1
        return out, int(relabelled.max()) + 2

    def _joined_pieces(self, unseen: np.ndarray) -> Tuple[int, np.ndarray]:
        """(count, labels) of ``unseen`` cells, grouped by the connected parts of the mask grown by half of
        ``unseen_join`` (so that pieces nearer each other than that share a label); 0 off the mask."""
        reach = int(round(self.model.config.unseen_join / 2.0 / self.model.grid.geometry.resolution))
        if reach <= 0:
            return cv2.connectedComponents(unseen.astype(np.uint8), connectivity=8)
        disc = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * reach + 1, 2 * reach + 1))
        count, labels = cv2.connectedComponents(cv2.dilate(unseen.astype(np.uint8), disc), connectivity=8)
        return count, np.where(unseen, labels, 0).astype(labels.dtype)


def _cells_by_label(labels: np.ndarray, count: int) -> List[Tuple[np.ndarray, np.ndarray]]:
    """(rows, cols) of the cells of each label 0..count-1, from one sort of the grid."""
    flat = labels.ravel()
    order = np.argsort(flat, kind="stable")
    bounds = np.searchsorted(flat[order], np.arange(count + 1))
    width = labels.shape[1]
    return [(order[bounds[k]:bounds[k + 1]] // width, order[bounds[k]:bounds[k + 1]] % width) for k in range(count)]
