"""Vectorised intersection of planar rays with segments and circles.

A ray is an origin (m) and a unit direction; a hit distance is measured along the
ray in metres; ``inf`` means no hit. Works on all rays x all shapes at once.
"""
from __future__ import annotations

from typing import Tuple

import numpy as np

from minitask5.sim import kernels


def ray_segment_distances(origin: np.ndarray, directions: np.ndarray, segments: np.ndarray,
                          t_min: float = 0.0) -> np.ndarray:
    """Distances (N, S) from ``origin`` (2,) along ``directions`` (N, 2) to ``segments`` (S, 2, 2).

    Hits nearer than ``t_min`` (m) are ignored; misses are ``inf``.
    """
    n, s = directions.shape[0], segments.shape[0]
    if n == 0 or s == 0:
        return np.full((n, s), np.inf)
    a = segments[:, 0, :]
    edge = segments[:, 1, :] - a  # (S, 2)
    offset = a - origin  # (S, 2)
    dx, dy = directions[:, 0:1], directions[:, 1:2]  # (N, 1)
    denom = dx * edge[None, :, 1] - dy * edge[None, :, 0]  # cross(d, e): (N, S)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (offset[None, :, 0] * edge[None, :, 1] - offset[None, :, 1] * edge[None, :, 0]) / denom
        u = (offset[None, :, 0] * dy - offset[None, :, 1] * dx) / denom
        hit = (np.abs(denom) > 1e-12) & (t >= t_min) & (u >= 0.0) & (u <= 1.0)  # NaN (a point segment): no hit
    return np.where(hit, t, np.inf)


def ray_circle_distances(origin: np.ndarray, directions: np.ndarray, circles: np.ndarray,
                         t_min: float = 0.0) -> np.ndarray:
    """Distances (N, C) from ``origin`` along ``directions`` (N, 2) to the rims of ``circles`` (C, 3).

    The first crossing beyond ``t_min`` counts (an origin inside a circle sees its far rim).
    """
    n, c = directions.shape[0], circles.shape[0]
    if n == 0 or c == 0:
        return np.full((n, c), np.inf)
    rel = origin[None, :] - circles[:, :2]  # (C, 2)
    b = directions @ rel.T  # (N, C): d . (o - c)
    cc = np.sum(rel ** 2, axis=1) - circles[:, 2] ** 2  # (C,)
    disc = b ** 2 - cc[None, :]
    root = np.sqrt(np.maximum(disc, 0.0))
    near = -b - root
    far = -b + root
    t = np.where(near >= t_min, near, np.where(far >= t_min, far, np.inf))
    return np.where(disc >= 0.0, t, np.inf)


def first_hits(origin: np.ndarray, directions: np.ndarray, segments: np.ndarray, circles: np.ndarray,
               t_min: float = 0.0) -> Tuple[np.ndarray, np.ndarray]:
    """Nearest hit per ray: distances (N,) and which shape, as an index into segments then circles."""
    circle_distances = ray_circle_distances(origin, directions, circles, t_min)
    if segments.shape[0] + circles.shape[0] == 0:
        return np.full(directions.shape[0], np.inf), np.full(directions.shape[0], -1)
    if kernels.COMPILED:
        return kernels.first_hits(origin, directions, segments, circle_distances, t_min)
    both = np.concatenate([ray_segment_distances(origin, directions, segments, t_min), circle_distances], axis=1)
    which = np.argmin(both, axis=1)
    return both[np.arange(both.shape[0]), which], which


def unit_vectors(angles: np.ndarray) -> np.ndarray:
    """Unit direction vectors (N, 2) for ``angles`` (N,) in radians."""
    return np.stack([np.cos(angles), np.sin(angles)], axis=1)
