"""The explorer's own localiser on a real TurtleBot3's sensors: time per scan and pose error.

A scripted drive round the training world in the simulator with the real-TurtleBot3 laser (LDS-01
zeros, lost returns, range noise) and odometry 2 % long and 3 % over-turning, scans at 5 Hz. Each
scan goes to the matcher (mapping/scan_match.py) as the explorer gives it; its pose is compared
with the true laser pose. Baselines in the same run: odometry alone, and the correlative window
search the explorer's bags benchmark used before (+-0.1 m, +-0.06 rad in 2 cm / 0.01 rad steps on
a likelihood field of the grid built from the matched poses).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import List, Sequence, Tuple

import cv2
import numpy as np

from minitask5.common.geometry import Pose
from minitask5.mapping.occupancy import GridConfig, OccupancyGrid
from minitask5.mapping.scan_match import MatchConfig, ScanMatcher
from minitask5.robot import WAFFLE
from minitask5.scan import ScanPoints, classify_scan, compose, inverse_pose, zero_means_no_return
from minitask5.sim.laser import LaserConfig
from minitask5.sim.simulator import OdometryNoise, SimConfig, Simulator
from minitask5.world import open_world

REAL_LASER = LaserConfig(noise_std=0.01, noise_relative=0.0175, no_return_zero=True, dropout=0.01, dark_dropout=0.5,
                         grazing_dropout=0.5)
REAL_ODOMETRY = OdometryNoise(linear=0.01, angular=0.02, yaw_drift=0.002, linear_scale_error=0.02,
                              angular_scale_error=0.03)
# (v m/s, w rad/s, seconds): south down the spawn corridor, east into the big room, north past the tiles
TOUR = ((0.0, -0.8, 2.0), (0.2, 0.0, 24.0), (0.0, 0.8, 2.0), (0.2, 0.0, 6.0), (0.0, 0.8, 2.0), (0.2, 0.0, 4.0))


@dataclass(frozen=True)
class Recorded:
    """One scan as the explorer gets it: the laser's odometry pose, the classified scan, and the truth."""

    odom_pose: Pose
    scan: ScanPoints
    true_pose: Pose
    odom_error: float  # m: how far odometry (placed at the spawn) is from the true position


def drive(seed: int = 4, legs: Sequence[Tuple[float, float, float]] = TOUR, world: str = "comp4034_training",
          scan_every: int = 20) -> Tuple[Pose, List[Recorded]]:
    """The spawn pose and every ``scan_every``-th physics step's scan (5 Hz at 100 Hz physics) of a scripted drive."""
    sim = Simulator(open_world(world), SimConfig(laser=REAL_LASER, odometry_noise=REAL_ODOMETRY, seed=seed))
    spawn = (sim.body.x, sim.body.y, sim.body.yaw)
    offset = (WAFFLE.scan_xyz[0], WAFFLE.scan_xyz[1], 0.0)
    cfg, out = REAL_LASER, []
    for v, w, seconds in legs:
        for step in range(int(round(seconds / sim.config.physics_dt))):
            sim.command(v, w)
            sim.step()
            if step % scan_every:
                continue
            ranges = sim.scan()
            scan = classify_scan(ranges, 0.0, cfg.angle_increment, cfg.range_min, cfg.range_max,
                                 zero_no_return=zero_means_no_return(ranges, "auto"))
            out.append(Recorded(compose((sim.odom.x, sim.odom.y, sim.odom.yaw), offset), scan,
                                sim.sensor_pose(WAFFLE.scan_xyz), sim.odom_error()))
    return spawn, out


def _error(pose: Pose, truth: Pose) -> float:
    return math.hypot(pose[0] - truth[0], pose[1] - truth[1])


def run_matcher(spawn: Pose, recorded: List[Recorded]) -> Tuple[List[float], List[float]]:
    """Seconds per scan and position errors (m) of the explorer's matcher, started at the spawn."""
    matcher = ScanMatcher(MatchConfig(), correction=spawn)
    times, errors = [], []
    for r in recorded:
        started = time.perf_counter()
        pose = matcher.pose_for(r.odom_pose, r.scan)
        times.append(time.perf_counter() - started)
        errors.append(_error(pose, r.true_pose))
    return times, errors


def run_correlative(spawn: Pose, recorded: List[Recorded], search_xy: float = 0.1, step_xy: float = 0.02,
                    search_yaw: float = 0.06, step_yaw: float = 0.01, sigma: float = 0.05
                    ) -> Tuple[List[float], List[float]]:
    """The baseline: exhaustive window search on a likelihood field of the grid built so far."""
    grid = OccupancyGrid(GridConfig())
    correction, times, errors = spawn, [], []
    steps = np.arange(-search_xy, search_xy + 1e-9, step_xy)
    dx, dy = (a.ravel() for a in np.meshgrid(steps, steps))
    for r in recorded:
        started = time.perf_counter()
        predicted = compose(correction, r.odom_pose)
        pose = predicted
        if int(grid.occupied().sum()) >= 200 and r.scan.hits.shape[0] >= 30:
            distance = cv2.distanceTransform((~grid.occupied()).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
            field = np.exp(-(distance * grid.geometry.resolution) ** 2 / (2 * sigma ** 2))
            pose = _best_in_window(field, grid, r.scan.hits, predicted, dx, dy,
                                   np.arange(-search_yaw, search_yaw + 1e-9, step_yaw))
            correction = compose(pose, inverse_pose(*r.odom_pose))
        times.append(time.perf_counter() - started)
        grid.update(pose, r.scan)
        errors.append(_error(pose, r.true_pose))
    return times, errors


def _best_in_window(field: np.ndarray, grid: OccupancyGrid, hits: np.ndarray, predicted: Pose, dx: np.ndarray,
                    dy: np.ndarray, turns: np.ndarray) -> Pose:
    g = grid.geometry
    best, best_score = predicted, -1.0
    for dyaw in turns:
        yaw = predicted[2] + dyaw
        c, s = math.cos(yaw), math.sin(yaw)
        x = predicted[0] + c * hits[:, 0] - s * hits[:, 1]
        y = predicted[1] + s * hits[:, 0] + c * hits[:, 1]
        cols = np.clip(np.floor((x[None, :] + dx[:, None] - g.origin_x) / g.resolution).astype(int), 0, g.width - 1)
        rows = np.clip(np.floor((y[None, :] + dy[:, None] - g.origin_y) / g.resolution).astype(int), 0, g.height - 1)
        scores = field[rows, cols].sum(axis=1)
        k = int(np.argmax(scores))
        if scores[k] > best_score:
            best_score, best = float(scores[k]), (predicted[0] + float(dx[k]), predicted[1] + float(dy[k]), yaw)
    return best


def bench_localise() -> None:
    """Print the table of docs/benchmarks.md "The explorer's own localiser"."""
    spawn, recorded = drive()
    odometry = [r.odom_error for r in recorded]
    ours_t, ours_e = run_matcher(spawn, recorded)
    base_t, base_e = run_correlative(spawn, recorded)
    print(f"{len(recorded)} scans at 5 Hz, {sum(leg[2] for leg in TOUR):.0f} s of driving; real-TurtleBot3 "
          f"laser and odometry (2 % long, 3 % over-turning)")
    print("| poses | ms per scan (median / max) | error mean (m) | error max (m) |")
    print("|---|---|---|---|")
    print(f"| odometry alone | - | {np.mean(odometry):.3f} | {np.max(odometry):.3f} |")
    for name, times, errors in (("correlative window (baseline)", base_t, base_e),
                                ("point-to-line ICP (the explorer's)", ours_t, ours_e)):
        print(f"| {name} | {1000 * np.median(times):.1f} / {1000 * np.max(times):.1f} | {np.mean(errors):.3f} | "
              f"{np.max(errors):.3f} |")
    print(f"speed: the explorer's matcher takes {np.median(ours_t) / np.median(base_t):.2f}x the baseline's "
          f"median time per scan; error {np.mean(ours_e) / np.mean(base_e):.2f}x")
