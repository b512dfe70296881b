"""Compiled inner loops of the simulator's camera (numba), used where numba is installed.

Each kernel gives exactly the arrays of the numpy code it stands in for (sim/camera.py keeps that code;
test_sim_kernels compares the two, bytes and all, on random scenes and the worlds): the same floating-point
operations in the same order, one rounding each, and the same tie order as a stable sort. Without numba
(or with the environment variable MINITASK5_NUMPY_SIM=1) the simulator runs the numpy code. The kernels are
plain Python loops underneath, so the tests can check their logic where numba is absent too, on small cases.
numba caches the compiled code beside this file (or in its user cache where that is read-only).
"""
from __future__ import annotations

import os
from typing import Callable, Tuple, TypeVar

import numpy as np

try:  # an optional accelerator: Debian's python3-numba, or pip's numba
    import numba
except ImportError:  # pragma: no cover - exercised on the Noetic tier, which has no numba
    numba = None

F = TypeVar("F", bound=Callable)
COMPILED = numba is not None and os.environ.get("MINITASK5_NUMPY_SIM", "") != "1"
DENOM_EPS = 1e-12  # raycast.ray_segment_distances: rays parallel to a segment miss it


def _compile(function: F) -> F:
    return numba.njit(cache=True, nogil=True)(function) if numba is not None else function


@_compile
def nearest_layers(origin: np.ndarray, directions: np.ndarray, col_cos: np.ndarray, segments: np.ndarray,
                   circle_distances: np.ndarray, max_depth: float, layers: int
                   ) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per column ray (``directions`` (W, 2) unit vectors from ``origin`` (2,) m, ``col_cos`` (W,) the cosine
    to the optical axis), its ``layers`` nearest shapes by depth (distance x col_cos; inf beyond
    ``max_depth`` m) among ``segments`` (S, 2, 2) m then circles, whose distances (W, C) m are given: (shape
    numbers (W, L) into segments then circles, distances (W, L) m, depths (W, L) m), nearest first, equal
    depths in shape order, as ``np.argsort(depth, kind="stable")[:, :layers]`` orders them."""
    width, count = directions.shape[0], segments.shape[0] + circle_distances.shape[1]
    order = np.zeros((width, layers), dtype=np.int64)
    layer_distance = np.full((width, layers), np.inf)
    layer_depth = np.full((width, layers), np.inf)
    for w in range(width):
        dx, dy, cos = directions[w, 0], directions[w, 1], col_cos[w]
        filled = 0
        for p in range(count):
            if p < segments.shape[0]:
                ax, ay = segments[p, 0, 0], segments[p, 0, 1]
                ex, ey = segments[p, 1, 0] - ax, segments[p, 1, 1] - ay
                ox, oy = ax - origin[0], ay - origin[1]
                denom = dx * ey - dy * ex
                distance = np.inf
                if abs(denom) > DENOM_EPS:
                    t = (ox * ey - oy * ex) / denom
                    u = (ox * dy - oy * dx) / denom
                    if t >= 0.0 and u >= 0.0 and u <= 1.0:
                        distance = t
            else:
                distance = circle_distances[w, p - segments.shape[0]]
            depth = distance * cos
            if depth > max_depth:
                depth = np.inf
            if filled == layers and not depth < layer_depth[w, layers - 1]:
                continue  # not nearer than the farthest kept: an equal depth keeps the earlier shape
            slot = min(filled, layers - 1)
            while slot > 0 and layer_depth[w, slot - 1] > depth:
                order[w, slot], layer_distance[w, slot] = order[w, slot - 1], layer_distance[w, slot - 1]
                layer_depth[w, slot] = layer_depth[w, slot - 1]
                slot -= 1
            order[w, slot], layer_distance[w, slot], layer_depth[w, slot] = p, distance, depth
            filled = min(filled + 1, layers)
    return order, layer_distance, layer_depth


@_compile
def paint_runs(image: np.ndarray, columns: np.ndarray, first_rows: np.ndarray, last_rows: np.ndarray,
               colors: np.ndarray) -> None:
    """Paint vertical runs of ``image`` (H, W, 3) uint8 in place: column ``columns[k]``, rows ``first_rows[k]``
    to ``last_rows[k]`` in ``colors[k]`` (N, 3) uint8."""
    for k in range(columns.shape[0]):
        column = columns[k]
        for row in range(first_rows[k], last_rows[k] + 1):
            for channel in range(3):
                image[row, column, channel] = colors[k, channel]
