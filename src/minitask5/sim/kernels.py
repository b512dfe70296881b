"""Compiled inner loops of the simulator's camera, laser and laser coverage, where numba is installed.

Each kernel gives exactly the arrays of the numpy code it stands in for (sim/camera.py, raycast.py and
coverage.py keep that code; test_sim_kernels compares the two, bytes and all, on random scenes and the
worlds): the same floating-point operations in the same order, one rounding each, and the same tie order as a
stable sort. Without numba (or with MINITASK5_NUMPY_SIM=1: common/compiled.py) the simulator runs the numpy
code. The kernels are plain Python loops underneath, so the tests check their logic where numba is absent too,
on small cases.
"""
from __future__ import annotations

from typing import Tuple

import numpy as np

from minitask5.common.compiled import COMPILED, compile_loops, numba

__all__ = ["COMPILED", "first_hits", "mark_beams", "nearest_layers", "paint_columns", "warm_up"]
DENOM_EPS = 1e-12  # raycast.ray_segment_distances: rays parallel to a segment miss it


@compile_loops
def ray_segment(x: float, y: float, dx: float, dy: float, segment: np.ndarray, t_min: float) -> float:
    """Distance (m) from (``x``, ``y``) m along the unit vector (``dx``, ``dy``) to ``segment`` (2, 2) m, inf for
    a miss or a hit nearer than ``t_min`` m: raycast.ray_segment_distances for one ray and one segment."""
    ax, ay = segment[0, 0], segment[0, 1]
    ex, ey = segment[1, 0] - ax, segment[1, 1] - ay
    ox, oy = ax - x, ay - y
    denom = dx * ey - dy * ex
    if abs(denom) > DENOM_EPS:
        t = (ox * ey - oy * ex) / denom
        u = (ox * dy - oy * dx) / denom
        if t >= t_min and u >= 0.0 and u <= 1.0:
            return t
    return np.inf


@compile_loops
def nearest_layers(origin: np.ndarray, directions: np.ndarray, col_cos: np.ndarray, segments: np.ndarray,
                   circle_distances: np.ndarray, max_depth: float, layers: int
                   ) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per column ray (``directions`` (W, 2) unit vectors from ``origin`` (2,) m, ``col_cos`` (W,) the cosine
    to the optical axis), its ``layers`` nearest shapes by depth (distance x col_cos) among ``segments``
    (S, 2, 2) m then circles, whose distances (W, C) m are given: (shape numbers (W, L) into segments then
    circles, distances (W, L) m, depths (W, L) m), nearest first, equal depths in shape order, as
    ``np.argsort(depth, kind="stable")[:, :layers]`` orders them, for every hit within ``max_depth`` m; the
    layers left over hold depth inf (their shape numbers and distances say nothing).

    Where the rays turn one way across less than half a circle (a camera's columns), a segment is tried only
    on the columns whose rays lie in the angle it subtends (found by bisection, two columns wider either
    side): the others miss it."""
    width, n_segments = directions.shape[0], segments.shape[0]
    order = np.zeros((width, layers), dtype=np.int64)
    layer_distance = np.full((width, layers), np.inf)
    layer_depth = np.full((width, layers), np.inf)
    filled = np.zeros(width, dtype=np.int64)
    turn = _turn_of(directions)
    for p in range(n_segments):
        lo, hi = _columns_facing(origin, directions, segments[p], turn)
        for w in range(lo, hi + 1):
            distance = ray_segment(origin[0], origin[1], directions[w, 0], directions[w, 1], segments[p], 0.0)
            _keep_nearest(w, p, distance, distance * col_cos[w], max_depth, order, layer_distance, layer_depth,
                          filled)
    for c in range(circle_distances.shape[1]):
        for w in range(width):
            distance = circle_distances[w, c]
            _keep_nearest(w, n_segments + c, distance, distance * col_cos[w], max_depth, order, layer_distance,
                          layer_depth, filled)
    return order, layer_distance, layer_depth


@compile_loops
def _keep_nearest(w: int, p: int, distance: float, depth: float, max_depth: float, order: np.ndarray,
                  layer_distance: np.ndarray, layer_depth: np.ndarray, filled: np.ndarray) -> None:
    """Insert shape ``p`` (tried in increasing order per column) into column ``w``'s nearest layers if its
    ``depth`` (m) is within ``max_depth`` and nearer than the farthest kept (an equal depth keeps the earlier)."""
    layers = order.shape[1]
    if not depth <= max_depth:
        return
    if filled[w] == layers and not depth < layer_depth[w, layers - 1]:
        return
    slot = min(filled[w], layers - 1)
    while slot > 0 and layer_depth[w, slot - 1] > depth:
        order[w, slot], layer_distance[w, slot] = order[w, slot - 1], layer_distance[w, slot - 1]
        layer_depth[w, slot] = layer_depth[w, slot - 1]
        slot -= 1
    order[w, slot], layer_distance[w, slot], layer_depth[w, slot] = p, distance, depth
    filled[w] = min(filled[w] + 1, layers)


@compile_loops
def _turn_of(directions: np.ndarray) -> float:
    """+1 (or -1) where every ray is turned left (right) of the one before and the last is turned the same way
    from the first (they span less than half a circle), else 0."""
    width = directions.shape[0]
    if width < 2:
        return 0.0
    first = directions[0, 0] * directions[1, 1] - directions[0, 1] * directions[1, 0]
    turn = 1.0 if first > 0.0 else -1.0
    for w in range(width - 1):
        if (directions[w, 0] * directions[w + 1, 1] - directions[w, 1] * directions[w + 1, 0]) * turn <= 0.0:
            return 0.0
    span = directions[0, 0] * directions[width - 1, 1] - directions[0, 1] * directions[width - 1, 0]
    return turn if span * turn > 0.0 else 0.0


@compile_loops
def _columns_facing(origin: np.ndarray, directions: np.ndarray, segment: np.ndarray, turn: float
                    ) -> Tuple[int, int]:
    """(first, last) column whose ray may hit ``segment`` (all of them unless ``turn`` says how the rays are
    ordered): those within the angle the segment subtends from ``origin``, two columns wider either side."""
    width = directions.shape[0]
    ax, ay = segment[0, 0] - origin[0], segment[0, 1] - origin[1]
    bx, by = segment[1, 0] - origin[0], segment[1, 1] - origin[1]
    spread = ax * by - ay * bx
    if turn == 0.0 or abs(spread) <= 1e-9 * (abs(ax) + abs(ay)) * (abs(bx) + abs(by)) or spread != spread:
        return 0, width - 1  # no order to search, or the origin in line with the segment: try them all
    if spread < 0.0:
        ax, ay, bx, by = bx, by, ax, ay  # a ray hits it where it lies counterclockwise of a and clockwise of b
    lo, hi = _side_span(directions, ax, ay, 1.0)
    lo2, hi2 = _side_span(directions, bx, by, -1.0)
    lo, hi = max(lo, lo2), min(hi, hi2)
    if lo > hi:
        return 0, -1
    return max(lo - 2, 0), min(hi + 2, width - 1)


@compile_loops
def _side_span(directions: np.ndarray, vx: float, vy: float, side: float) -> Tuple[int, int]:
    """The columns whose rays d have side x cross(v, d) >= 0: a run at one end (the rays turn one way through
    less than half a circle, so the sign changes once at most), found by bisection; (0, -1) if none."""
    width = directions.shape[0]
    first = side * (vx * directions[0, 1] - vy * directions[0, 0]) >= 0.0
    last = side * (vx * directions[width - 1, 1] - vy * directions[width - 1, 0]) >= 0.0
    if first and last:
        return 0, width - 1
    if not first and not last:
        return 0, -1
    lo, hi = 0, width - 1  # the predicate differs at lo and hi: find where it switches
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if (side * (vx * directions[mid, 1] - vy * directions[mid, 0]) >= 0.0) == first:
            lo = mid
        else:
            hi = mid
    return (0, lo) if first else (hi, width - 1)


@compile_loops
def paint_columns(image: np.ndarray, origin: np.ndarray, directions: np.ndarray, shapes: np.ndarray,
                  distances: np.ndarray, depths: np.ndarray, heights: np.ndarray, colors: np.ndarray,
                  segment_normals: np.ndarray, circles: np.ndarray, z: float, cy: float, fx: float) -> None:
    """Paint each column's nearest hits (``shapes``, ``distances`` m, ``depths`` m: (W, L) as
    :func:`nearest_layers` gives them) onto ``image`` (H, W, 3) uint8, nearer over farther, shaded by incidence:
    camera._shown_runs, _shaded_colors and _paint_runs in one pass. Shapes number ``segment_normals`` (S, 2)
    then ``circles`` (C, >= 2: centre first) and index ``heights`` (m) and ``colors`` (0-255); the camera is
    ``z`` m up, its principal row ``cy`` px, focal length ``fx`` px; rays along ``directions`` (W, 2) from
    ``origin`` (2,) m."""
    height, width, layers = image.shape[0], shapes.shape[0], shapes.shape[1]
    n_segments = segment_normals.shape[0]
    firsts = np.zeros((width, layers), dtype=np.int64)  # each column's shown runs: rows, colours, how many
    lasts = np.zeros((width, layers), dtype=np.int64)
    rgbs = np.zeros((width, layers, 3), dtype=np.uint8)
    counts = np.zeros(width, dtype=np.int64)
    for w in range(width):
        nearer_first = height  # the first row of every nearer hit drawn so far: a farther one shows only above
        for layer in range(layers):
            depth, shape = depths[w, layer], shapes[w, layer]
            top = cy - fx * (heights[shape] - z) / depth
            bottom = cy + fx * z / depth
            if np.isnan(top):
                top = np.inf
            if np.isnan(bottom):
                bottom = -np.inf
            first = int(min(max(np.ceil(top - 0.5), 0.0), float(height)))
            last = int(min(max(np.floor(bottom - 0.5), -1.0), float(height - 1)))
            if not (np.isfinite(depth) and first <= last):
                continue
            last_shown = min(last, nearer_first - 1)
            nearer_first = min(nearer_first, first)
            if first > last_shown:
                continue
            dx, dy = directions[w, 0], directions[w, 1]
            if shape < n_segments:
                nx, ny = segment_normals[shape, 0], segment_normals[shape, 1]
            else:
                distance = distances[w, layer]
                nx = origin[0] + dx * distance - circles[shape - n_segments, 0]
                ny = origin[1] + dy * distance - circles[shape - n_segments, 1]
                norm = max(np.sqrt(nx * nx + ny * ny), 1e-12)
                nx, ny = nx / norm, ny / norm
            shade = 0.45 + 0.55 * abs(nx * dx + ny * dy)
            # nearest first, each run wholly above the ones before it: filled from the last slot up, the runs end
            # in order of their first row
            counts[w] += 1
            at = layers - counts[w]
            firsts[w, at], lasts[w, at] = first, last_shown
            for channel in range(3):
                value = min(max(np.float32(colors[shape, channel] * shade), np.float32(0.0)), np.float32(255.0))
                rgbs[w, at, channel] = np.uint8(value)
    # painted row by row (the image's memory order; a column's runs are disjoint, so any order gives the same):
    # per column, the colour it paints now (if ``inside``), the run it is in or comes to next, and the row where
    # that changes
    colour = np.zeros((width, 3), dtype=np.uint8)
    inside = np.zeros(width, dtype=np.bool_)
    run = layers - counts
    change = np.full(width, height, dtype=np.int64)
    for w in range(width):
        if counts[w] > 0:
            change[w] = firsts[w, run[w]]
    for row in range(height):
        for w in range(width):
            if row == change[w]:
                _next_run(w, row, height, firsts, lasts, rgbs, colour, inside, run, change)
            if inside[w]:
                image[row, w, 0], image[row, w, 1], image[row, w, 2] = colour[w, 0], colour[w, 1], colour[w, 2]


@compile_loops
def _next_run(w: int, row: int, height: int, firsts: np.ndarray, lasts: np.ndarray, rgbs: np.ndarray,
              colour: np.ndarray, inside: np.ndarray, run: np.ndarray, change: np.ndarray) -> None:
    """:func:`paint_columns`' column ``w`` at ``row``, where its run ends or the next begins: step on."""
    if inside[w]:  # the run ended on the row before
        inside[w] = False
        run[w] += 1
        change[w] = firsts[w, run[w]] if run[w] < firsts.shape[1] else height
    if row == change[w]:
        k = run[w]
        inside[w], change[w] = True, lasts[w, k] + 1
        colour[w, 0], colour[w, 1], colour[w, 2] = rgbs[w, k, 0], rgbs[w, k, 1], rgbs[w, k, 2]


@compile_loops
def mark_beams(seen: np.ndarray, x: float, y: float, cos_heading: np.ndarray, sin_heading: np.ndarray,
               lengths: np.ndarray, along: np.ndarray, origin_x: float, origin_y: float, resolution: float) -> None:
    """Set the cells of ``seen`` (H, W) bool (rows with y, columns with x, ``resolution`` m, lower left corner at
    (``origin_x``, ``origin_y``) m) that beams from (``x``, ``y``) m cross: beam b along (``cos_heading[b]``,
    ``sin_heading[b]``), sampled at ``along`` (S,) m up to its length ``lengths[b]`` m (past it, its end again)."""
    height, width = seen.shape
    for b in range(lengths.shape[0]):
        for s in range(along.shape[0]):
            reach = min(along[s], lengths[b])
            col = np.floor((x + cos_heading[b] * reach - origin_x) / resolution)
            row = np.floor((y + sin_heading[b] * reach - origin_y) / resolution)
            if 0 <= row < height and 0 <= col < width:
                seen[int(row), int(col)] = True


@compile_loops
def first_hits(origin: np.ndarray, directions: np.ndarray, segments: np.ndarray, circle_distances: np.ndarray,
               t_min: float) -> Tuple[np.ndarray, np.ndarray]:
    """Per ray (``directions`` (N, 2) from ``origin`` (2,) m), the nearest hit beyond ``t_min`` m among
    ``segments`` (S, 2, 2) m then circles, whose distances (N, C) m are given: (distances (N,) m, inf for
    none; shape numbers (N,), the first of equal distances, 0 for none), as raycast.first_hits's argmin."""
    count = directions.shape[0]
    distances = np.full(count, np.inf)
    which = np.zeros(count, dtype=np.int64)
    for n in range(count):
        for p in range(segments.shape[0] + circle_distances.shape[1]):
            if p < segments.shape[0]:
                distance = ray_segment(origin[0], origin[1], directions[n, 0], directions[n, 1], segments[p], t_min)
            else:
                distance = circle_distances[n, p - segments.shape[0]]
            if distance < distances[n]:
                distances[n], which[n] = distance, p
    return distances, which


def warm_up() -> None:
    """Compile (or load from numba's cache) every kernel for the argument types the simulator passes, so that
    processes forked after this call never compile (evaluation/forked.py's server calls it once)."""
    if numba is None:
        return
    origin, directions = np.zeros(2), np.array([[1.0, 0.0]])
    segments, no_circles = np.array([[[1.0, -1.0], [1.0, 1.0]]]), np.zeros((1, 0))
    nearest_layers(origin, directions, np.ones(1), segments, no_circles, 30.0, 1)
    first_hits(origin, directions, segments, no_circles, 0.12)
    image = np.zeros((2, 1, 3), dtype=np.uint8)
    paint_columns(image, origin, directions, np.zeros((1, 1), dtype=np.int64), np.ones((1, 1)), np.ones((1, 1)),
                  np.ones(1), np.ones((1, 3)), np.ones((1, 2)), np.zeros((0, 3)), 0.1, 1.0, 1.0)
    mark_beams(np.zeros((2, 2), dtype=bool), 0.0, 0.0, np.ones(1), np.zeros(1), np.ones(1), np.zeros(1), 0.0, 0.0, 0.05)
