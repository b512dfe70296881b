"""Scan-to-map matching: each scan's pose refined against the walls seen so far, and the map -> odom
correction that follows from it, as a localiser keeps it.

The map the scans are matched against is a cloud of wall points with their normals (one point per
``voxel``-sized square, from the hits of scans already placed; or from a prebuilt map's occupied
cells). A scan's hits, placed at a candidate pose, should lie on those walls: the residual of each
hit is its distance, along the wall's normal, to its nearest wall point (point-to-line ICP; a hit
beyond the end of a wall mapped so far lies on the wall's line and does not pull the pose along
it). The pose predicted from odometry adds three residuals (how far the candidate is from it, over
a spread that grows with how far odometry says the laser moved since the last scan), which hold
the pose where the walls cannot tell (along a bare corridor) and keep a robot that stands still
where it is. Walls are added from scans taken ``map_every_xy`` / ``map_every_yaw`` apart, so that a
still robot does not thicken them with its own range noise. SciPy's ``cKDTree`` finds the
nearest wall points and ``least_squares`` (trust region, soft-L1 loss) solves for the pose;
correspondences are found again a few times. A fit is taken when enough hits end on walls and it
moved the pose less than the step limits; otherwise the prediction stands. Poses (x, y, yaw) in
m and rad, in the map frame.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import List, Optional, Tuple

import cv2
import numpy as np
from scipy.optimize import least_squares
from scipy.spatial import cKDTree

from minitask5.common.geometry import Pose, wrap_angle
from minitask5.common.gridgeom import GridGeometry
from minitask5.mapping.occupancy import OccupancyGrid
from minitask5.scan import ScanPoints, compose, inverse_pose


@dataclass(frozen=True)
class MatchConfig:
    """How hits are weighed (m), how far a scan may move its pose (m, rad), and when to trust a fit."""

    sigma: float = 0.03  # m: spread of a hit about its wall
    max_pair_distance: float = 0.3  # m: a hit farther than this from every wall point is not paired
    # The prior is tight (a real waffle's odometry is off by a few % of each step): where the walls do not
    # constrain the pose (along a corridor), scan noise must not move it; where they do, hundreds of hits
    # outweigh it. A loose prior (2 cm + 20 % of the step) let the pose wander 10-20 cm along corridors.
    prior_xy: float = 0.005  # m: spread of the odometry prediction's error over one scan, standing still
    prior_yaw: float = 0.002  # rad
    prior_per_metre: float = 0.05  # m of spread added per m odometry moved since the last scan
    prior_per_radian: float = 0.05  # rad of spread added per rad odometry turned
    map_every_xy: float = 0.1  # m the laser moves between two scans whose walls are added
    map_every_yaw: float = 0.1  # rad
    max_step_xy: float = 0.3  # m: a fit farther than this from the prediction is refused
    max_step_yaw: float = 0.2  # rad
    iterations: int = 4  # times the pairs are found again
    max_hits: int = 180  # hits used per scan, evenly spaced (all when fewer)
    voxel: float = 0.03  # m: one wall point per square of this size
    neighbour_gap: float = 0.15  # m: neighbouring hits nearer than this give a hit its wall's normal
    normal_span: int = 2  # neighbours on either side of a hit that its wall's normal is fitted to
    min_map_points: int = 50  # wall points the map needs before scans are matched against it
    min_hits: int = 30  # hits a scan needs to be matched
    min_inliers: int = 30  # hits that must end within 2 sigma of a wall for a fit to count


def hit_normals(hits: np.ndarray, max_gap: float, span: int = 2) -> Tuple[np.ndarray, np.ndarray]:
    """Unit normals (N, 2) of the walls under ``hits`` (N, 2, in beam order), each the least-squares
    line through the hit and its ``span`` neighbours on either side, and which hits have them all
    within ``max_gap`` (m) of the next (the others have no normal)."""
    n = hits.shape[0]
    if n < 2 * span + 1:
        return np.zeros((n, 2)), np.zeros(n, dtype=bool)
    shifts = [np.roll(hits, k, axis=0) for k in range(-span, span + 1)]  # (2 span + 1) x (N, 2)
    window = np.stack(shifts, axis=1)  # (N, 2 span + 1, 2), beam order
    gaps = np.hypot(*(window[:, 1:] - window[:, :-1]).transpose(2, 0, 1))
    ok = np.all(gaps < max_gap, axis=1)
    centred = window - window.mean(axis=1, keepdims=True)
    sxx, syy = np.sum(centred[..., 0] ** 2, axis=1), np.sum(centred[..., 1] ** 2, axis=1)
    sxy = np.sum(centred[..., 0] * centred[..., 1], axis=1)
    along = 0.5 * np.arctan2(2.0 * sxy, sxx - syy)  # the direction of the line through the window
    normals = np.stack([-np.sin(along), np.cos(along)], axis=1)
    normals[~ok] = 0.0
    return normals, ok


class WallPoints:
    """The walls seen so far: points (N, 2) m and unit normals (N, 2), one per ``voxel`` square."""

    def __init__(self, voxel: float):
        self.voxel = voxel
        self.points = np.zeros((0, 2))
        self.normals = np.zeros((0, 2))
        self._keys: set = set()

    def add(self, points: np.ndarray, normals: np.ndarray) -> int:
        """Keep the points (map frame) whose square holds none yet; returns how many were kept."""
        keys = np.floor(points / self.voxel).astype(np.int64)
        fresh = []
        for i, key in enumerate(map(tuple, keys)):
            if key not in self._keys:
                self._keys.add(key)
                fresh.append(i)
        if fresh:
            self.points = np.concatenate([self.points, points[fresh]])
            self.normals = np.concatenate([self.normals, normals[fresh]])
        return len(fresh)

    def add_grid(self, occupied: np.ndarray, geometry: GridGeometry) -> int:
        """Wall points from a grid's occupied cells (a prebuilt map), normals from the occupancy gradient."""
        smooth = cv2.GaussianBlur(occupied.astype(np.float32), (5, 5), 1.0)
        grad_x = cv2.Sobel(smooth, cv2.CV_32F, 1, 0, ksize=3)
        grad_y = cv2.Sobel(smooth, cv2.CV_32F, 0, 1, ksize=3)
        rows, cols = np.nonzero(occupied)
        gradient = np.stack([grad_x[rows, cols], grad_y[rows, cols]], axis=1).astype(float)
        length = np.hypot(gradient[:, 0], gradient[:, 1])
        edge = length > 1e-3  # cells inside a thick wall have no direction: not used
        normals = gradient[edge] / length[edge, None]
        return self.add(geometry.centers_of(rows[edge], cols[edge]), normals)

    def near(self, x: float, y: float, radius: float) -> np.ndarray:
        """Indices of the points within ``radius`` (m) of (x, y) (a square window)."""
        return np.flatnonzero((np.abs(self.points[:, 0] - x) <= radius) & (np.abs(self.points[:, 1] - y) <= radius))


def _place(points: np.ndarray, pose: np.ndarray) -> np.ndarray:
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return np.stack([pose[0] + c * points[:, 0] - s * points[:, 1], pose[1] + s * points[:, 0] + c * points[:, 1]],
                    axis=1)


def fit_pose(points: np.ndarray, normals: np.ndarray, hits: np.ndarray, predicted: Pose, prior: np.ndarray,
             config: MatchConfig) -> Tuple[Pose, int]:
    """The pose near ``predicted`` (whose error has spread ``prior``: x, y m, yaw rad) that puts ``hits``
    (N, 2, laser frame) on the walls ``points`` with ``normals`` (M, 2, map), and how many hits end
    within 2 sigma of a wall there."""
    tree = cKDTree(points)
    start = np.asarray(predicted, dtype=float)
    pose = start.copy()
    for _ in range(config.iterations):
        distance, index = tree.query(_place(hits, pose), distance_upper_bound=config.max_pair_distance)
        paired = np.isfinite(distance)
        if paired.sum() < config.min_hits:
            break
        local, wall, normal = hits[paired], points[index[paired]], normals[index[paired]]

        def residuals(p: np.ndarray) -> np.ndarray:
            along = np.sum(normal * (_place(local, p) - wall), axis=1)
            return np.concatenate([along / config.sigma, (p - start) / prior])

        def jacobian(p: np.ndarray) -> np.ndarray:
            c, s = math.cos(p[2]), math.sin(p[2])
            turn = np.stack([-s * local[:, 0] - c * local[:, 1], c * local[:, 0] - s * local[:, 1]], axis=1)
            rows = np.stack([normal[:, 0], normal[:, 1], np.sum(normal * turn, axis=1)], axis=1) / config.sigma
            return np.vstack([rows, np.diag(1.0 / prior)])

        moved = least_squares(residuals, pose, jac=jacobian, method="trf", loss="soft_l1", x_scale=prior).x
        step = np.abs(moved - pose)
        pose = moved
        if step[0] < 1e-3 and step[1] < 1e-3 and step[2] < 1e-3:
            break
    placed = _place(hits, pose)
    distance, index = tree.query(placed, distance_upper_bound=config.max_pair_distance)
    paired = np.isfinite(distance)
    along = np.abs(np.sum(normals[index[paired]] * (placed[paired] - points[index[paired]]), axis=1))
    inliers = int(np.sum(along < 2.0 * config.sigma))
    return (float(pose[0]), float(pose[1]), wrap_angle(pose[2])), inliers


class ScanMatcher:
    """Keeps the map -> odom correction and the wall points; turns each odometry pose into a matched map pose."""

    def __init__(self, config: MatchConfig = MatchConfig(), correction: Pose = (0.0, 0.0, 0.0)):
        self.config = config
        self.correction: Pose = correction
        self.walls = WallPoints(config.voxel)
        self.matched = 0  # scans whose fit was taken
        self.refused = 0  # scans matched but left at the prediction (too few hits on walls, too big a step)
        self._last_odom: Optional[Pose] = None  # the laser's odometry pose at the previous scan
        self._mapped_at: Optional[Pose] = None  # the map pose of the latest scan whose walls were added

    def pose_for(self, odom_pose: Pose, scan: ScanPoints, reach: float = 4.0) -> Pose:
        """The map pose of the laser for ``scan``, given the laser's ``odom_pose``; updates the correction and
        adds the scan's walls. ``reach`` (m): wall points within this of the prediction are matched against."""
        cfg = self.config
        predicted = compose(self.correction, odom_pose)
        pose = predicted
        hits = scan.hits
        if hits.shape[0] >= cfg.min_hits:
            nearby = self.walls.near(predicted[0], predicted[1], reach)
            if nearby.size >= cfg.min_map_points:
                used = hits if hits.shape[0] <= cfg.max_hits else \
                    hits[np.linspace(0, hits.shape[0] - 1, cfg.max_hits).astype(int)]
                pose = self._accept(predicted, *fit_pose(self.walls.points[nearby], self.walls.normals[nearby], used,
                                                         predicted, self._prior(odom_pose), cfg))
        self._last_odom = odom_pose
        if pose is not predicted:
            self.correction = compose(pose, inverse_pose(*odom_pose))
        if self._mapped_at is None or _moved(self._mapped_at, pose, cfg.map_every_xy, cfg.map_every_yaw):
            self._mapped_at = pose
            self._add_walls(hits, pose)
        return pose

    def _prior(self, odom_pose: Pose) -> np.ndarray:
        """Spread (x, y m, yaw rad) of the prediction's error: more the farther odometry moved since the last scan."""
        cfg = self.config
        if self._last_odom is None:
            return np.array([cfg.max_step_xy, cfg.max_step_xy, cfg.max_step_yaw])
        moved = math.hypot(odom_pose[0] - self._last_odom[0], odom_pose[1] - self._last_odom[1])
        turn = odom_pose[2] - self._last_odom[2]
        turned = abs(wrap_angle(turn))
        xy = cfg.prior_xy + cfg.prior_per_metre * moved
        return np.array([xy, xy, cfg.prior_yaw + cfg.prior_per_radian * turned])

    def _accept(self, predicted: Pose, pose: Pose, inliers: int) -> Pose:
        cfg = self.config
        step = math.hypot(pose[0] - predicted[0], pose[1] - predicted[1])
        turn = abs(wrap_angle(pose[2] - predicted[2]))
        if inliers < cfg.min_inliers or step > cfg.max_step_xy or turn > cfg.max_step_yaw:
            self.refused += 1
            return predicted
        self.matched += 1
        return pose

    def _add_walls(self, hits: np.ndarray, pose: Pose) -> None:
        normals, ok = hit_normals(hits, self.config.neighbour_gap, self.config.normal_span)
        if ok.any():
            c, s = math.cos(pose[2]), math.sin(pose[2])
            turned = np.stack([c * normals[ok, 0] - s * normals[ok, 1], s * normals[ok, 0] + c * normals[ok, 1]],
                              axis=1)
            self.walls.add(_place(hits[ok], np.asarray(pose)), turned)

    def seed(self, grid: OccupancyGrid) -> None:
        """Match against a prebuilt map's walls too (its occupied cells, in the map frame)."""
        self.walls.add_grid(grid.occupied(), grid.geometry)


def _moved(a: Pose, b: Pose, xy: float, yaw: float) -> bool:
    """Whether ``b`` lies at least ``xy`` m or ``yaw`` rad from ``a``."""
    turn = b[2] - a[2]
    return math.hypot(b[0] - a[0], b[1] - a[1]) >= xy or abs(wrap_angle(turn)) >= yaw


def matched_poses(grid: OccupancyGrid, odom_poses: List[Optional[Pose]], scans: List[ScanPoints],
                  config: Optional[MatchConfig] = None) -> List[Optional[Pose]]:
    """Insert each scan into ``grid`` at its matched pose; returns the poses (None where odometry had none)."""
    matcher = ScanMatcher(config or MatchConfig())
    poses: List[Optional[Pose]] = []
    for odom_pose, scan in zip(odom_poses, scans):
        if odom_pose is None:
            poses.append(None)
            continue
        pose = matcher.pose_for(odom_pose, scan)
        grid.update(pose, scan)
        poses.append(pose)
    return poses
