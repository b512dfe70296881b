"""Laser scans as the sensor_msgs/LaserScan spec defines them, turned into points.

A reading is a hit when finite and inside [range_min, range_max]; ``+inf`` is "no return"
(free up to the maximum range); NaN, values below ``range_min`` (some drivers send 0.0)
and other out-of-range values carry no information. Points are in the laser's frame (m).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ScanPoints:
    """Classified beams: hit points (N, 2) m, their ranges (N,) m, and the angles (M,) rad of no-return beams."""

    hits: np.ndarray
    hit_ranges: np.ndarray
    hit_angles: np.ndarray
    no_return_angles: np.ndarray


def classify_scan(ranges: np.ndarray, angle_min: float, angle_increment: float, range_min: float,
                  range_max: float) -> ScanPoints:
    """Split a scan's readings into hits, no-returns and ignored readings (see module doc)."""
    readings = np.asarray(ranges, dtype=float)
    angles = angle_min + angle_increment * np.arange(readings.size)
    with np.errstate(invalid="ignore"):
        hit = np.isfinite(readings) & (readings >= range_min) & (readings <= range_max)
    no_return = np.isposinf(readings)
    r, a = readings[hit], angles[hit]
    return ScanPoints(hits=np.stack([r * np.cos(a), r * np.sin(a)], axis=1), hit_ranges=r, hit_angles=a,
                      no_return_angles=angles[no_return])


def transform_points(points: np.ndarray, x: float, y: float, yaw: float) -> np.ndarray:
    """``points`` (N, 2) given in a frame at pose (x, y, yaw) of the target frame, in the target frame."""
    c, s = np.cos(yaw), np.sin(yaw)
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    return np.stack([x + c * pts[:, 0] - s * pts[:, 1], y + s * pts[:, 0] + c * pts[:, 1]], axis=1)


def inverse_pose(x: float, y: float, yaw: float) -> tuple:
    """The pose of the parent frame in a child frame at (x, y, yaw)."""
    c, s = np.cos(yaw), np.sin(yaw)
    return float(-c * x - s * y), float(s * x - c * y), float(-yaw)


def compose(a: tuple, b: tuple) -> tuple:
    """Pose ``b`` (given in frame ``a``) expressed in ``a``'s parent: a * b."""
    ax, ay, ayaw = a
    bx, by, byaw = b
    c, s = np.cos(ayaw), np.sin(ayaw)
    yaw = ayaw + byaw
    return float(ax + c * bx - s * by), float(ay + s * bx + c * by), float(np.arctan2(np.sin(yaw), np.cos(yaw)))
