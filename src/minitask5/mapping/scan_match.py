"""Correlative scan-to-map matching: odometry poses corrected by fitting each scan to the map so far.

For every scan, the pose predicted from odometry (with the correction found so far) is searched
over a small window of translations and headings; each candidate is scored by the sum, over the
scan's hits, of a likelihood field (exp(-d^2 / 2 sigma^2), d the distance (m) to the nearest
occupied cell of the grid). The best candidate becomes the scan's pose, and the map -> odom
correction is updated from it, as a localiser would. Poses (x, y, yaw) in m and rad.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Tuple

import cv2
import numpy as np

from minitask5.mapping.occupancy import OccupancyGrid
from minitask5.scan import ScanPoints, compose, inverse_pose

Pose = Tuple[float, float, float]


@dataclass(frozen=True)
class MatchConfig:
    """Search window (m, rad), its steps, the likelihood field's spread (m) and when to trust a match."""

    search_xy: float = 0.1
    step_xy: float = 0.02
    search_yaw: float = 0.06
    step_yaw: float = 0.01
    sigma: float = 0.05
    min_map_cells: int = 200  # occupied cells the map needs before scans are matched against it
    min_hits: int = 30  # hits a scan needs to be matched


def likelihood_field(grid: OccupancyGrid, sigma: float) -> np.ndarray:
    """(H, W) float32: exp(-d^2 / 2 sigma^2), d the distance (m) from each cell to the nearest occupied one."""
    occupied = grid.occupied()
    distance = cv2.distanceTransform((~occupied).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    distance *= grid.geometry.resolution
    return np.exp(-(distance ** 2) / (2.0 * sigma ** 2)).astype(np.float32)


def best_pose(field: np.ndarray, grid: OccupancyGrid, hits: np.ndarray, predicted: Pose,
              config: MatchConfig) -> Tuple[Pose, float]:
    """The candidate pose near ``predicted`` whose transformed ``hits`` (N, 2, laser frame) score highest."""
    geometry = grid.geometry
    res = geometry.resolution
    steps = np.arange(-config.search_xy, config.search_xy + 1e-9, config.step_xy)
    dx, dy = (a.ravel() for a in np.meshgrid(steps, steps))
    best, best_score = predicted, -1.0
    for dyaw in np.arange(-config.search_yaw, config.search_yaw + 1e-9, config.step_yaw):
        yaw = predicted[2] + dyaw
        c, s = math.cos(yaw), math.sin(yaw)
        x = predicted[0] + c * hits[:, 0] - s * hits[:, 1]
        y = predicted[1] + s * hits[:, 0] + c * hits[:, 1]
        cols = np.floor((x[None, :] + dx[:, None] - geometry.origin_x) / res).astype(np.int64)
        rows = np.floor((y[None, :] + dy[:, None] - geometry.origin_y) / res).astype(np.int64)
        inside = (rows >= 0) & (rows < geometry.height) & (cols >= 0) & (cols < geometry.width)
        values = np.where(inside, field[np.clip(rows, 0, geometry.height - 1), np.clip(cols, 0, geometry.width - 1)],
                          0.0)
        scores = values.sum(axis=1)
        k = int(np.argmax(scores))
        if scores[k] > best_score:
            best_score = float(scores[k])
            best = (predicted[0] + float(dx[k]), predicted[1] + float(dy[k]), math.atan2(math.sin(yaw), math.cos(yaw)))
    return best, best_score / max(hits.shape[0], 1)


class ScanMatcher:
    """Keeps the map -> odom correction; turns each odometry pose into a matched map pose."""

    def __init__(self, config: MatchConfig = MatchConfig()):
        self.config = config
        self.correction: Pose = (0.0, 0.0, 0.0)
        self.matched = 0

    def pose_for(self, grid: OccupancyGrid, odom_pose: Pose, scan: ScanPoints) -> Pose:
        """The map pose to insert ``scan`` at, given the laser's ``odom_pose``; updates the correction."""
        predicted = compose(self.correction, odom_pose)
        if scan.hits.shape[0] < self.config.min_hits or int(grid.occupied().sum()) < self.config.min_map_cells:
            return predicted
        field = likelihood_field(grid, self.config.sigma)
        pose, _ = best_pose(field, grid, scan.hits, predicted, self.config)
        self.correction = compose(pose, inverse_pose(*odom_pose))
        self.matched += 1
        return pose


def matched_poses(grid: OccupancyGrid, odom_poses: list, scans: list, config: Optional[MatchConfig] = None) -> list:
    """Insert each scan into ``grid`` at its matched pose; returns the poses (None where odometry had none)."""
    matcher = ScanMatcher(config or MatchConfig())
    poses = []
    for odom_pose, scan in zip(odom_poses, scans):
        if odom_pose is None:
            poses.append(None)
            continue
        pose = matcher.pose_for(grid, odom_pose, scan)
        grid.update(pose, scan)
        poses.append(pose)
    return poses
