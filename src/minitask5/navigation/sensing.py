"""What the navigator takes from a scan: the costmap's marks, and the points near the body for the safety check.

Shared by the navigator node and the in-process mission engine. Poses (x, y, yaw) in the global frame
(m, rad); points in base_footprint unless named otherwise.
"""
from __future__ import annotations

from typing import Optional, Tuple

import numpy as np

from minitask5.common.geometry import Pose
from minitask5.navigation.costmap import Costmap
from minitask5.scan import FRONT_HALF_ANGLE, ScanPoints, inverse_pose, transform_points

NEAR_POINTS_RANGE = 1.5  # m: scan points within this range of the robot feed the safety check
NEAR_KEEPOUT_RANGE = 1.0  # m: tile cells within this range of the robot feed the safety check
SMOOTH_HALF_WINDOW = 2  # beams each side whose median range a hit is pulled to, on a surface
SMOOTH_BAND = 0.03  # m: a hit this near its neighbours' median lies on the same surface (3 sigma of Gazebo's noise)


def mark_scan(costmap: Costmap, laser_pose: Pose, scan: ScanPoints, raytrace_range: float) -> None:
    """Mark the scan's hits and clear along its beams (no-return beams out to ``raytrace_range`` m)."""
    hits = transform_points(scan.hits, *laser_pose)
    angles = scan.no_return_angles + laser_pose[2]
    ends = np.stack([laser_pose[0] + raytrace_range * np.cos(angles),
                     laser_pose[1] + raytrace_range * np.sin(angles)], axis=1)
    costmap.update_scan(np.array(laser_pose[:2]), hits, ends)


class NearPoints:
    """The safety check's points: the scan's hits near the body (surface noise smoothed, :func:`smoothed_hits`),
    worked out once per scan (scans come at 5 Hz, the navigator cycles at 10 Hz), and the tile cells near the
    body at the pose of each call."""

    def __init__(self) -> None:
        self._scan: Optional[ScanPoints] = None
        self._hits = np.zeros((0, 2))
        self._clearance = NEAR_POINTS_RANGE

    def __call__(self, scan: ScanPoints, scan_in_base: Pose, costmap: Costmap, pose: Optional[Pose]
                 ) -> Tuple[np.ndarray, float]:
        """(points, clearance): hits and tile cells near the body (base frame, m), and the distance ahead (m) to
        the nearest hit in the front sector. ``scan_in_base`` is the laser's fixed mount on the base."""
        if scan is not self._scan:
            self._scan = scan
            self._hits, self._clearance = near_hits(scan, scan_in_base)
        return np.concatenate([self._hits, keepout_points(costmap, pose)]), self._clearance


def near_hits(scan: ScanPoints, scan_in_base: Pose) -> Tuple[np.ndarray, float]:
    """(hits, clearance): the scan's smoothed hits within NEAR_POINTS_RANGE (base frame, m), and the distance
    ahead (m) to the nearest of them in the front sector."""
    in_base = transform_points(smoothed_hits(scan), *scan_in_base)
    near = in_base[np.hypot(in_base[:, 0], in_base[:, 1]) <= NEAR_POINTS_RANGE]
    ahead = near[(near[:, 0] > 0) & (np.abs(np.arctan2(near[:, 1], near[:, 0])) < FRONT_HALF_ANGLE)]
    clearance = float(np.min(ahead[:, 0])) if ahead.size else NEAR_POINTS_RANGE
    return near, clearance


def keepout_points(costmap: Costmap, pose: Optional[Pose]) -> np.ndarray:
    """Centres of tile cells within NEAR_KEEPOUT_RANGE of the robot at ``pose``, in the base frame (N, 2) m."""
    geometry = costmap.geometry
    if geometry is None or pose is None:
        return np.zeros((0, 2))
    centres = costmap.keepout_centres()
    if centres.shape[0] == 0:
        return np.zeros((0, 2))
    centres = centres[np.hypot(centres[:, 0] - pose[0], centres[:, 1] - pose[1]) <= NEAR_KEEPOUT_RANGE]
    return transform_points(centres, *inverse_pose(*pose))


def smoothed_hits(scan: ScanPoints) -> np.ndarray:
    """The scan's hits (laser frame, m), each on a surface pulled to the median range of its beam and the
    SMOOTH_HALF_WINDOW beams each side: along a wall the noise's nearest points, which the safety check's
    clearance takes, come in by ~2.5 sigma and refused every move of a body beside it. A hit farther than
    SMOOTH_BAND from that median (a chair leg, an edge) is kept as it is, so nothing thin is lost."""
    ranges, angles = scan.hit_ranges, scan.hit_angles
    if ranges.size < 3:
        return scan.hits
    step = float(np.median(np.diff(angles)))  # rad between neighbouring beams
    window = []
    for shift in range(-SMOOTH_HALF_WINDOW, SMOOTH_HALF_WINDOW + 1):
        index = np.clip(np.arange(ranges.size) + shift, 0, ranges.size - 1)
        neighbour = np.where(np.abs(angles[index] - angles - shift * step) <= 0.5 * abs(step), ranges[index], np.nan)
        window.append(neighbour)
    median = nan_median_of_rows(np.stack(window))
    smooth = np.where(np.abs(ranges - median) <= SMOOTH_BAND, median, ranges)
    return np.stack([smooth * np.cos(angles), smooth * np.sin(angles)], axis=1)


def nan_median_of_rows(stack: np.ndarray) -> np.ndarray:
    """np.nanmedian(stack, axis=0) of a (K >= 1, N) array, value for value, without its overhead on small K: NaNs
    sort last, so a column's median is its middle sorted value (of an even count, the mean of the middle two)."""
    ordered = np.sort(stack, axis=0)
    count = np.count_nonzero(~np.isnan(stack), axis=0)
    columns = np.arange(stack.shape[1])
    upper = ordered[count // 2, columns]
    lower = ordered[np.maximum(count // 2 - 1, 0), columns]
    median = np.where(count % 2 == 1, upper, (lower + upper) / 2)
    return np.where(count == 0, np.nan, median)
