"""Planar shapes shared by the world loader, the simulator and the evaluator.

All coordinates are metres in the ``map`` frame (REP-103: x east, y north),
angles are radians counter-clockwise from +x. No ROS imports.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Tuple, Union

import numpy as np

Point = Tuple[float, float]
Pose = Tuple[float, float, float]  # x, y (m), yaw (rad, counter-clockwise from +x)


def wrap_angle(angle: float) -> float:
    """``angle`` (rad) wrapped into [-pi, pi]."""
    return math.atan2(math.sin(angle), math.cos(angle))


@dataclass(frozen=True)
class Polygon:
    """A convex or concave polygon given by its vertices in counter-clockwise order (m)."""

    vertices: Tuple[Point, ...]

    def as_array(self) -> np.ndarray:
        """Vertices as a float array of shape (N, 2), metres."""
        return np.asarray(self.vertices, dtype=float)

    def edges(self) -> np.ndarray:
        """Edges as an array of shape (N, 2, 2): start and end point of each edge."""
        v = self.as_array()
        return np.stack([v, np.roll(v, -1, axis=0)], axis=1)

    def bounds(self) -> Tuple[float, float, float, float]:
        """Axis-aligned bounds (xmin, ymin, xmax, ymax) in metres."""
        v = self.as_array()
        return float(v[:, 0].min()), float(v[:, 1].min()), float(v[:, 0].max()), float(v[:, 1].max())


@dataclass(frozen=True)
class Circle:
    """A disc: centre (m) and radius (m)."""

    center: Point
    radius: float

    def bounds(self) -> Tuple[float, float, float, float]:
        """Axis-aligned bounds (xmin, ymin, xmax, ymax) in metres."""
        x, y = self.center
        r = self.radius
        return x - r, y - r, x + r, y + r


Footprint = Union[Polygon, Circle]


def rectangle(center: Point, size: Tuple[float, float], yaw: float) -> Polygon:
    """The rectangle of full extent ``size`` (own x, y; m) centred at ``center``, rotated by ``yaw`` (rad)."""
    cx, cy = center
    hx, hy = size[0] / 2.0, size[1] / 2.0
    c, s = math.cos(yaw), math.sin(yaw)
    corners = ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy))
    return Polygon(tuple((cx + c * u - s * v, cy + s * u + c * v) for u, v in corners))


def points_in_polygon(points: np.ndarray, polygon: Polygon) -> np.ndarray:
    """Boolean mask of which ``points`` (shape (M, 2), m) lie inside ``polygon`` (even-odd rule)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    px, py = pts[:, 0:1], pts[:, 1:2]
    edges = polygon.edges()
    x0, y0 = edges[:, 0, 0], edges[:, 0, 1]
    x1, y1 = edges[:, 1, 0], edges[:, 1, 1]
    crosses = (y0 > py) != (y1 > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_at = x0 + (py - y0) * (x1 - x0) / (y1 - y0)
    inside = np.logical_and(crosses, px < x_at)
    return np.count_nonzero(inside, axis=1) % 2 == 1


def points_in_circle(points: np.ndarray, circle: Circle) -> np.ndarray:
    """Boolean mask of which ``points`` (shape (M, 2), m) lie inside or on ``circle``."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    d2 = (pts[:, 0] - circle.center[0]) ** 2 + (pts[:, 1] - circle.center[1]) ** 2
    return d2 <= circle.radius ** 2


def points_in_footprint(points: np.ndarray, shape: Footprint) -> np.ndarray:
    """Boolean mask of which ``points`` (shape (M, 2), m) lie inside ``shape``."""
    if isinstance(shape, Circle):
        return points_in_circle(points, shape)
    return points_in_polygon(points, shape)
