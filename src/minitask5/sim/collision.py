"""Overlap tests of the rectangular footprint against many rectangles and circles.

Rectangles are oriented boxes (centre, unit axes, half extents) and the test is the
separating axis theorem on the four box axes; circles are tested against the rectangle's
nearest point. Everything in metres in one frame. Touching (distance 0) counts as overlap.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class OrientedBoxes:
    """B rectangles: centres (B, 2) m, unit x axes (B, 2), unit y axes (B, 2), half extents (B, 2) m."""

    centers: np.ndarray
    x_axes: np.ndarray
    y_axes: np.ndarray
    half: np.ndarray

    @staticmethod
    def from_corners(corners: np.ndarray) -> "OrientedBoxes":
        """Boxes from rectangle corners (B, 4, 2) given in order around each rectangle."""
        corners = np.asarray(corners, dtype=float).reshape(-1, 4, 2)
        side_x = corners[:, 1] - corners[:, 0]
        side_y = corners[:, 3] - corners[:, 0]
        len_x = np.linalg.norm(side_x, axis=1)
        len_y = np.linalg.norm(side_y, axis=1)
        return OrientedBoxes(
            centers=corners.mean(axis=1),
            x_axes=side_x / np.maximum(len_x, 1e-12)[:, None],
            y_axes=side_y / np.maximum(len_y, 1e-12)[:, None],
            half=np.stack([len_x, len_y], axis=1) / 2.0,
        )


def rectangle_overlaps_boxes(center: np.ndarray, half: np.ndarray, yaw: float, boxes: OrientedBoxes,
                             margin: float = 0.0) -> np.ndarray:
    """Which ``boxes`` overlap the rectangle at ``center`` with half extents ``half`` and heading ``yaw``.

    The rectangle is grown by ``margin`` (m) on every side.
    """
    if boxes.centers.shape[0] == 0:
        return np.zeros(0, dtype=bool)
    ax = np.array([np.cos(yaw), np.sin(yaw)])
    ay = np.array([-ax[1], ax[0]])
    hx, hy = half[0] + margin, half[1] + margin
    d = boxes.centers - center
    # projections of the boxes' axes on the rectangle's axes: |u . a| terms
    ux_ax, ux_ay = np.abs(boxes.x_axes @ ax), np.abs(boxes.x_axes @ ay)
    uy_ax, uy_ay = np.abs(boxes.y_axes @ ax), np.abs(boxes.y_axes @ ay)
    bx, by = boxes.half[:, 0], boxes.half[:, 1]
    separated = np.abs(d @ ax) > hx + bx * ux_ax + by * uy_ax
    separated |= np.abs(d @ ay) > hy + bx * ux_ay + by * uy_ay
    separated |= np.abs(np.sum(d * boxes.x_axes, axis=1)) > bx + hx * ux_ax + hy * ux_ay
    separated |= np.abs(np.sum(d * boxes.y_axes, axis=1)) > by + hx * uy_ax + hy * uy_ay
    return ~separated


def rectangle_overlaps_circles(center: np.ndarray, half: np.ndarray, yaw: float,
                               circles: np.ndarray, margin: float = 0.0) -> np.ndarray:
    """Which ``circles`` (C, 3: x, y, radius) overlap the rectangle at ``center`` with ``half`` and ``yaw``."""
    if circles.shape[0] == 0:
        return np.zeros(0, dtype=bool)
    c, s = np.cos(yaw), np.sin(yaw)
    rel = circles[:, :2] - center
    local = np.stack([c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]], axis=1)
    nearest = np.clip(local, -half, half)
    return np.sum((local - nearest) ** 2, axis=1) <= (circles[:, 2] + margin) ** 2
