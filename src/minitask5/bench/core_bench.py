"""Speed of the mapping and perception core, each figure with a baseline measured in the same run.

- Grid update for one 360-beam scan at 0.05 m, against the coursework's per-beam update: trigonometry
  per beam, its ``get_line`` Bresenham, one numpy cell at a time (free along the line, occupied at the end).
- Frontier extraction on 400x400 and 2000x2000 grids (half explored), against a pure-Python
  scan of every cell's four neighbours on the 400x400 grid.
- Blob detection on a 640x480 simulator frame, against one colour centroid per mask from image
  moments (the coursework's approach, which does far less).
"""
from __future__ import annotations

import math
import time
from typing import Callable, Dict

import cv2
import numpy as np

from minitask5.common.gridgeom import GridGeometry
from minitask5.mapping.frontiers import find_frontiers
from minitask5.mapping.occupancy import GridConfig, OccupancyGrid
from minitask5.perception.blobs import DEFAULT_CLASSES, class_mask, detect_blobs
from minitask5.scan import classify_scan
from minitask5.sim.simulator import Simulator
from minitask5.world import open_world


def _median_ms(func: Callable[[], object], repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        func()
        times.append(time.perf_counter() - t0)
    return 1000.0 * float(np.median(times))


def get_line(start, end):
    """Bresenham's line as the coursework used it (the RogueBasin recipe): a list of (x, y) cells."""
    x1, y1 = start
    x2, y2 = end
    dx, dy = x2 - x1, y2 - y1
    is_steep = abs(dy) > abs(dx)
    if is_steep:
        x1, y1, x2, y2 = y1, x1, y2, x2
    swapped = False
    if x1 > x2:
        x1, x2, y1, y2 = x2, x1, y2, y1
        swapped = True
    dx, dy = x2 - x1, y2 - y1
    error = int(dx / 2.0)
    ystep = 1 if y1 < y2 else -1
    y = y1
    points = []
    for x in range(x1, x2 + 1):
        points.append((y, x) if is_steep else (x, y))
        error -= abs(dy)
        if error < 0:
            y += ystep
            error += dx
    if swapped:
        points.reverse()
    return points


def coursework_update(grid: np.ndarray, pose, ranges, angle_min, angle_increment, range_max, geometry) -> None:
    """The coursework's per-beam loop: trigonometry per beam, get_line, one numpy cell at a time."""
    x, y, yaw = pose
    ox = int((x - geometry.origin_x) / geometry.resolution)
    oy = int((y - geometry.origin_y) / geometry.resolution)
    for i, r in enumerate(ranges):
        hit = math.isfinite(r)
        reach = r if hit else range_max
        angle = yaw + angle_min + i * angle_increment
        ex = int((x + reach * math.cos(angle) - geometry.origin_x) / geometry.resolution)
        ey = int((y + reach * math.sin(angle) - geometry.origin_y) / geometry.resolution)
        line = get_line((ox, oy), (ex, ey))
        for cx, cy in line[:-1]:
            grid[cy][cx] = max(-4.0, grid[cy][cx] - 0.4)
        if hit:
            grid[ey][ex] = min(4.0, grid[ey][ex] + 0.85)


def grid_update() -> Dict[str, float]:
    sim = Simulator(open_world("comp4034_training"))
    sim.body.x, sim.body.y, sim.body.yaw = 5.0, -1.0, 0.3  # an open part of the arena: long beams
    cfg = sim.config.laser
    ranges = sim.scan()
    scan = classify_scan(ranges, cfg.angle_min, cfg.angle_increment, cfg.range_min, cfg.range_max)
    pose = sim.sensor_pose((-0.064, 0.0, 0.122))
    grid = OccupancyGrid(GridConfig(initial_extent=(-3, -5, 7, 5)))
    grid.update(pose, scan)
    plain = np.zeros(grid.geometry.shape)
    # interleaved rounds, so that both sides see the same machine load; the ratio is the median of the rounds'
    ours_rounds, baseline_rounds = [], []
    for _ in range(15):
        ours_rounds.append(_median_ms(lambda: grid.update(pose, scan), 20))
        baseline_rounds.append(_median_ms(lambda: coursework_update(
            plain, pose, ranges.tolist(), cfg.angle_min, cfg.angle_increment, grid.config.max_free_range,
            grid.geometry), 1))
    ours, baseline = float(np.median(ours_rounds)), float(np.median(baseline_rounds))
    ratio = float(np.median(np.array(baseline_rounds) / np.array(ours_rounds)))
    beams = len(scan.hits) + len(scan.no_return_angles)
    return {"ours_ms": ours, "baseline_ms": baseline, "ratio": ratio, "beams": beams}


def half_explored(size: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    free = np.zeros((size, size), bool)
    free[:, : size // 2] = True
    free &= rng.random((size, size)) > 0.02  # speckled obstacles
    unknown = np.zeros((size, size), bool)
    unknown[:, size // 2:] = True
    unknown[rng.random((size, size)) < 0.01] = True
    unknown &= ~free
    return free, unknown, GridGeometry(0.05, 0.0, 0.0, size, size)


def naive_frontier_cells(free, unknown) -> int:
    count = 0
    h, w = free.shape
    free_l, unknown_l = free.tolist(), unknown.tolist()
    for r in range(h):
        for c in range(w):
            if free_l[r][c] and ((r > 0 and unknown_l[r - 1][c]) or (r < h - 1 and unknown_l[r + 1][c])
                                 or (c > 0 and unknown_l[r][c - 1]) or (c < w - 1 and unknown_l[r][c + 1])):
                count += 1
    return count


def frontier_extraction() -> Dict[str, float]:
    out = {}
    for size in (400, 2000):
        free, unknown, geometry = half_explored(size)
        out[f"ours_{size}_ms"] = _median_ms(lambda: find_frontiers(free, unknown, geometry, (1.0, 1.0)), 5)
    free, unknown, _ = half_explored(400)
    out["baseline_400_ms"] = _median_ms(lambda: naive_frontier_cells(free, unknown), 3)
    return out


def blob_detection() -> Dict[str, float]:
    sim = Simulator(open_world("comp4034_training"))
    sim.body.x, sim.body.y, sim.body.yaw = 0.9, 1.35, -1.45
    image = sim.image()
    ours = _median_ms(lambda: detect_blobs(image), 30)
    hsv = cv2.cvtColor(image, cv2.COLOR_RGB2HSV)

    def centroid_per_mask():
        for color in DEFAULT_CLASSES.values():
            cv2.moments(class_mask(hsv, color))

    baseline = _median_ms(lambda: (cv2.cvtColor(image, cv2.COLOR_RGB2HSV), centroid_per_mask()), 30)
    return {"ours_ms": ours, "baseline_ms": baseline, "blobs": len(detect_blobs(image))}
