"""The pinhole camera model of a horizontal camera: pixels <-> bearings and floor points.

Intrinsics come from sensor_msgs/CameraInfo (fx, fy, cx, cy in pixels) or, without it, from a
horizontal field of view. The camera's pose is planar (x, y, yaw in map) plus its height (m)
above the floor; it looks along yaw with no tilt (the TurtleBot3's cameras). Bearings are
radians counter-clockwise from the optical axis (image left is positive).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np


@dataclass(frozen=True)
class Intrinsics:
    fx: float
    fy: float
    cx: float
    cy: float
    width: int
    height: int

    @staticmethod
    def from_fov(width: int, height: int, hfov: float) -> "Intrinsics":
        f = (width / 2.0) / math.tan(hfov / 2.0)
        return Intrinsics(f, f, width / 2.0, height / 2.0, width, height)

    @staticmethod
    def problem_with(k, width: int, height: int) -> Optional[str]:
        """What makes CameraInfo's K (9 values, row-major) and its width x height unusable, naming the field."""
        if len(k) != 9:
            return f"field K holds {len(k)} values, not 9"
        values = {"fx (K[0])": k[0], "fy (K[4])": k[4], "cx (K[2])": k[2], "cy (K[5])": k[5]}
        bad = [name for name, value in values.items() if not math.isfinite(float(value))]
        if bad:
            return f"field K: {', '.join(bad)} not finite"
        if k[0] <= 0 or k[4] <= 0:
            return f"field K: focal lengths fx {k[0]} and fy {k[4]} must be positive"
        if width <= 0 or height <= 0:
            return f"fields width and height are {width} x {height}; need the calibrated image size"
        return None

    @staticmethod
    def from_k(k, width: int, height: int) -> "Intrinsics":
        """From CameraInfo's row-major K (9 values)."""
        return Intrinsics(float(k[0]), float(k[4]), float(k[2]), float(k[5]), int(width), int(height))

    def scaled_to(self, width: int, height: int) -> "Intrinsics":
        """The same camera for an image resized to ``width`` x ``height``."""
        sx, sy = width / self.width, height / self.height
        return Intrinsics(self.fx * sx, self.fy * sy, self.cx * sx, self.cy * sy, width, height)


@dataclass(frozen=True)
class CameraPose:
    """Camera position (m, map), heading (rad) and height above the floor (m)."""

    x: float
    y: float
    yaw: float
    height: float


def nearest_floor(intrinsics: Intrinsics, height: float) -> float:
    """Distance (m, along the optical axis) to the nearest floor the image shows: its bottom edge seen by a
    camera ``height`` m above the floor; inf when no row lies below the horizon."""
    below = intrinsics.height - intrinsics.cy  # px from the horizon to the image's bottom edge
    return height * intrinsics.fy / below if below > 0 else math.inf


def bearing_of_column(intrinsics: Intrinsics, u) -> np.ndarray:
    """Bearing (rad, left positive) of image column(s) ``u`` (px, pixel centres at +0.5)."""
    return np.arctan2(intrinsics.cx - np.asarray(u, dtype=float), intrinsics.fx)


def floor_distance_of_row(intrinsics: Intrinsics, pose: CameraPose, v) -> np.ndarray:
    """Forward distance (m) to the floor point seen at image row(s) ``v``; inf at or above the horizon."""
    below = np.asarray(v, dtype=float) - intrinsics.cy
    with np.errstate(divide="ignore"):
        return np.where(below > 0, intrinsics.fy * pose.height / np.where(below > 0, below, 1.0), np.inf)


def floor_points(intrinsics: Intrinsics, pose: CameraPose, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Map points (N, 2) on the floor seen at pixels (u, v), which must lie below the horizon."""
    depth = intrinsics.fy * pose.height / (np.asarray(v, dtype=float) - intrinsics.cy)
    lateral = (intrinsics.cx - np.asarray(u, dtype=float)) * depth / intrinsics.fx  # left positive
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    return np.stack([pose.x + c * depth - s * lateral, pose.y + s * depth + c * lateral], axis=1)


def direction(pose: CameraPose, bearing: float) -> Tuple[float, float]:
    return math.cos(pose.yaw + bearing), math.sin(pose.yaw + bearing)
