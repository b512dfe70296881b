"""Camera targets: views of the floor the camera has not seen (where a tile could hide), scored by path and
the area a view takes in. Positions in metres in the global frame, headings in radians."""
from __future__ import annotations

import math
from dataclasses import replace
from typing import TYPE_CHECKING, List, Optional, Tuple

import cv2
import numpy as np

from minitask5.explorer.target import Target
from minitask5.common.gridgeom import cells_by_label
from minitask5.mapping.blacklist import Blacklist
from minitask5.mapping.coverage import counts_in_sight
from minitask5.navigation.escape import TURN_RADIUS
from minitask5.robot import WAFFLE

if TYPE_CHECKING:
    from minitask5.explorer.model import WorldModel

VIEW_DISTANCE = 1.5  # m: how far from an unseen area its goal may be, looking at it
VIEW_CANDIDATES = 16  # goal cells of an area whose view of it is measured, spread from near to far
VIEW_NEAREST = 4  # and the cheapest few
VIEW_RAYS = 24  # rays across the camera's field of view when a goal's view is measured


class CameraTargets:
    """Targets facing floor the camera has not seen, over a :class:`WorldModel`."""

    def __init__(self, model: "WorldModel"):
        self.model = model

    def targets(self, unseen: np.ndarray, checked: np.ndarray, costs: np.ndarray, goal_costs: np.ndarray,
                blacklist: Blacklist, min_area: float, views_only: bool = False) -> List[Target]:
        """Areas of at least ``min_area`` m^2 of ``unseen`` cells (drivable, reachable, not ``checked`` by the
        camera), as targets facing into them.

        Areas larger than ``unseen_chunk`` squared are cut into squares of that side, each a target of its
        own: with a prebuilt map the whole floor is one unseen area, and one target for it (reached at
        once, at the robot's own cell) ended the mission. Each target's goal is a view of it (see
        ``_view_goal``) or, where no cell gives one, its cheapest reachable cell (a roomy one where there
        is one) that is not near a goal already given up. ``views_only`` (the end sweep of slivers): only
        targets with a view that takes in ``min_area`` of the area (driving into a sliver behind a box is how
        a body gets wedged), within ``sweep_reach`` of path; when none is that near, the nearest beyond it
        (hard_19 ended with 1.03 m^2 unseen in slivers all 3.2-7.7 m away). Each is tried once, so the sweep
        still ends.
        """
        geometry = self.model.grid.geometry
        res = geometry.resolution
        labels, count = self._areas(unseen)
        allowed = ~blacklist.mask(geometry)
        min_cells = min_area / res ** 2
        viewable = np.where(allowed & self._turn_safe(checked), goal_costs, np.inf)
        cells_of = cells_by_label(labels, count)
        out: List[Target] = []
        beyond_reach: List[Target] = []
        for label in range(1, count):
            rows, cols = cells_of[label]
            if rows.size < min_cells:
                continue
            cx, cy = geometry.origin_x + (cols.mean() + 0.5) * res, geometry.origin_y + (rows.mean() + 0.5) * res
            goal = self._view_goal(rows, cols, (cx, cy), viewable, min_area if views_only else 0.0)
            if goal is None and not views_only:
                goal = self._inside_goal(rows, cols, allowed, costs, goal_costs)
            if goal is None:
                continue
            gx, gy, path = goal
            area = rows.size * res ** 2
            score = path - self.model.config.frontiers.gain_weight * area
            yaw = math.atan2(cy - gy, cx - gx) if math.hypot(cx - gx, cy - gy) > res else 0.0
            target = Target(gx, gy, yaw, "sliver" if views_only else "unseen", score, path, area, (cx, cy),
                            one_try=views_only)
            # slivers far off wait for the near ones (an end sweep to and fro across the arena ran past 600 s)
            (beyond_reach if views_only and path > self.model.config.sweep_reach else out).append(target)
        if not out and beyond_reach:
            # all of them, nearest first: offered alone, the nearest was dropped the moment another's path came
            # out shorter or its view was missed for a cycle, and the robot ping-ponged between two to the limit
            out.extend(replace(t, score=t.path_m) for t in sorted(beyond_reach, key=lambda t: t.path_m))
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
        candidates = self._view_candidates(rows, cols, viewable)
        places = [geometry.center_of(row, col) for row, col, _ in candidates]
        yaws = [math.atan2(centre[1] - y, centre[0] - x) for x, y in places]
        best: Optional[Tuple[float, float, float]] = None
        best_score = math.inf
        for (_, _, path), (x, y), in_view in zip(candidates, places, self._in_view_m2(occupied, where, places, yaws)):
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

    def _in_view_m2(self, occupied: np.ndarray, where: np.ndarray, places: List[Tuple[float, float]],
                    yaws: List[float]) -> List[float]:
        """Area (m^2) of the ``where`` cells the camera would see from each of ``places`` (x, y) facing the yaw of
        ``yaws`` (m, rad, map)."""
        if not places:
            return []
        cfg, res = self.model.config.coverage, self.model.grid.geometry.resolution
        offsets = np.linspace(-cfg.hfov / 2, cfg.hfov / 2, VIEW_RAYS)
        xs, ys = zip(*places)
        angles = np.stack([yaw + offsets for yaw in yaws])
        counts = counts_in_sight(occupied, self.model.grid.geometry, np.array(xs), np.array(ys), angles,
                                 cfg.max_range, res * 0.5, where, self.model.near_floor / np.cos(offsets))
        return [int(count) * res ** 2 for count in counts]

    def _turn_safe(self, checked: np.ndarray) -> np.ndarray:
        """Cells (bool grid) where the body can turn on the spot over ``checked`` floor or walls only: nothing
        else within ``TURN_RADIUS`` (+ half a cell) of the centre."""
        hazard = ~checked & ~self.model.grid.occupied()
        if not hazard.any():
            return np.ones(hazard.shape, dtype=bool)
        res = self.model.grid.geometry.resolution
        distance = cv2.distanceTransform((~hazard).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE) * res
        return distance > TURN_RADIUS + res / 2.0

    def _areas(self, unseen: np.ndarray) -> Tuple[np.ndarray, int]:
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
