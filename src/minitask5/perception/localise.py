"""Where a blob is on the map: bearing from the camera model, range from the laser or the floor.

The range is the median of the laser hits whose bearing from the camera falls inside the
central part of the blob's column span (the laser sees the object's face); without such hits
it is the floor distance of the blob's bottom edge (where a standing object meets the floor).
The object's centre lies ``depth_offset`` beyond the face seen. Positions in map (m).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Optional, Tuple

import numpy as np

from minitask5.perception.blobs import Blob
from minitask5.perception.camera_model import CameraPose, Intrinsics, bearing_of_column, floor_distance_of_row


@dataclass(frozen=True)
class LocaliseConfig:
    depth_offset: float = 0.15  # m from the seen face to the object's centre (half a target's width)
    span_fraction: float = 0.6  # central share of the blob's columns whose laser hits count
    min_hits: int = 2
    max_range: float = 4.0  # m: farther estimates are not trusted
    laser_floor_agreement: float = 0.6  # m: a laser range this far from the floor estimate is another object


@dataclass(frozen=True)
class Sighting:
    """An estimated object position (m, map), its range from the camera (m), and how it was measured."""

    cls: str
    x: float
    y: float
    range: float
    bearing: float
    method: str  # "laser" or "floor"


def blob_bearings(blob: Blob, intrinsics: Intrinsics, fraction: float) -> Tuple[float, float, float]:
    """Bearings (rad) of the blob's centre column and of the edges of its central ``fraction``."""
    centre = 0.5 * (blob.left + blob.right + 1)
    half = 0.5 * (blob.right + 1 - blob.left) * fraction
    left, right, mid = bearing_of_column(intrinsics, [centre - half, centre + half, centre])
    return float(mid), float(left), float(right)


def laser_range(points_map: np.ndarray, pose: CameraPose, left: float, right: float, min_hits: int
                ) -> Optional[float]:
    """Median distance (m) from the camera to laser hits (N, 2 in map) within the bearing span."""
    if points_map.size == 0:
        return None
    dx, dy = points_map[:, 0] - pose.x, points_map[:, 1] - pose.y
    bearing = np.arctan2(dy, dx) - pose.yaw
    bearing = np.arctan2(np.sin(bearing), np.cos(bearing))
    inside = (bearing <= left) & (bearing >= right)
    if np.count_nonzero(inside) < min_hits:
        return None
    return float(np.median(np.hypot(dx[inside], dy[inside])))


def localise(blob: Blob, intrinsics: Intrinsics, pose: CameraPose, laser_points_map: np.ndarray,
             config: LocaliseConfig = LocaliseConfig()) -> Optional[Sighting]:
    """The map position of the object behind ``blob``, or None when its range cannot be trusted."""
    mid, left, right = blob_bearings(blob, intrinsics, config.span_fraction)
    floor = float(floor_distance_of_row(intrinsics, pose, blob.bottom + 1.0))
    floor_range = floor / max(math.cos(mid), 1e-6) if math.isfinite(floor) else math.inf
    measured = laser_range(laser_points_map, pose, left, right, config.min_hits)
    method = "laser"
    if measured is None or (math.isfinite(floor_range) and abs(measured - floor_range) > config.laser_floor_agreement):
        measured, method = floor_range, "floor"
    if not math.isfinite(measured) or measured > config.max_range:
        return None
    distance = measured + config.depth_offset
    heading = pose.yaw + mid
    return Sighting(blob.cls, pose.x + distance * math.cos(heading), pose.y + distance * math.sin(heading),
                    measured, mid, method)


GAP_COLUMNS = 8  # image columns sampled between two blobs to see what lies between them
GAP_MARGIN = 0.2  # m: a laser hit between two blobs this much nearer than both is in front of them


def seen_apart(first: Tuple[Blob, Sighting], second: Tuple[Blob, Sighting], intrinsics: Intrinsics,
               ranges: Callable[[np.ndarray], np.ndarray], min_distance: float) -> bool:
    """Whether two blobs of one class in one image are two objects: their sightings lie more than
    ``min_distance`` (m) apart and the image shows a gap between them whose laser ranges (``ranges``: bearing
    from the camera, rad -> nearest hit, m) reach at least as far as the nearer of the two, less ``GAP_MARGIN``:
    what lies between them is behind them. A box whose middle a nearer hydrant hides is seen as two slivers,
    one each side of the hydrant, each placed by its floor row up to 0.3 m off: not two boxes."""
    (blob_a, seen_a), (blob_b, seen_b) = sorted((first, second), key=lambda pair: pair[0].left)
    if math.hypot(seen_a.x - seen_b.x, seen_a.y - seen_b.y) <= min_distance:
        return False
    gap_left, gap_right = blob_a.right + 1, blob_b.left - 1
    if gap_right < gap_left:  # touching or overlapping: faces of one box, or one object behind the other
        return False
    columns = np.linspace(gap_left + 0.5, gap_right + 0.5, min(GAP_COLUMNS, gap_right - gap_left + 1))
    between = ranges(bearing_of_column(intrinsics, columns))
    return bool(np.all(between >= min(seen_a.range, seen_b.range) - GAP_MARGIN))
