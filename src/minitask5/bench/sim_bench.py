"""Real-time factor of the simulator core on a world, with the laser and camera at their rates.

The robot wanders reactively (forward; turn toward the freer side when the laser sees
something within 0.5 m ahead), so that every frame is rendered from a new pose and the drive
stays clear of walls, as in a mission. The baseline is a straightforward per-beam Python ray cast of the same
scan, timed in the same run, to show what vectorising the laser buys.
"""
from __future__ import annotations

import math
import time
from dataclasses import replace
from typing import Dict

import numpy as np

from minitask5.scan import FRONT_HALF_ANGLE
from minitask5.sim.camera import CameraConfig
from minitask5.sim.simulator import SimConfig, Simulator
from minitask5.world import World


def real_time_factor(world: World, width: int, height: int, sim_seconds: float = 20.0,
                     laser_rate: float = 5.0, camera_rate: float = 10.0) -> Dict[str, float]:
    """Sim seconds per wall second for physics at 100 Hz plus laser and camera at their rates."""
    config = replace(SimConfig(), camera=CameraConfig(width=width, height=height))
    sim = Simulator(world, config)
    steps = int(round(sim_seconds / config.physics_dt))
    laser_every = int(round(1.0 / (laser_rate * config.physics_dt)))
    camera_every = int(round(1.0 / (camera_rate * config.physics_dt)))
    camera_time = laser_time = 0.0
    angles = np.arctan2(np.sin(sim.laser.beam_angles), np.cos(sim.laser.beam_angles))
    front = np.abs(angles) < FRONT_HALF_ANGLE
    command = (0.2, 0.0)
    start = time.perf_counter()
    for i in range(steps):
        sim.command(*command)
        sim.step()
        if i % laser_every == 0:
            t0 = time.perf_counter()
            ranges = sim.scan()
            laser_time += time.perf_counter() - t0
            command = _wander(ranges, angles, front, command)
        if i % camera_every == 0:
            t0 = time.perf_counter()
            sim.image()
            camera_time += time.perf_counter() - t0
    wall = time.perf_counter() - start
    frames = steps // camera_every
    scans = steps // laser_every
    return {"real_time_factor": sim_seconds / wall, "collisions": len(sim.collisions),
            "path_m": sim.path_length, "camera_ms": 1000 * camera_time / max(frames, 1),
            "laser_ms": 1000 * laser_time / max(scans, 1),
            "physics_us": 1e6 * (wall - camera_time - laser_time) / steps}


def _wander(ranges: np.ndarray, angles: np.ndarray, front: np.ndarray, last: tuple) -> tuple:
    """Forward at 0.2 m/s; turn in place toward the freer side while something is within 0.5 m ahead."""
    near = np.where(np.isfinite(ranges), ranges, 3.5)
    if near[front].min() >= 0.5:
        return 0.2, 0.0
    if last[1] != 0.0:
        return 0.0, last[1]
    return 0.0, 1.0 if near[angles > 0].mean() >= near[angles < 0].mean() else -1.0


def naive_scan(sim: Simulator) -> np.ndarray:
    """The same scan cast beam by beam, segment by segment, in plain Python (the baseline)."""
    x, y, yaw = sim.sensor_pose((-0.064, 0.0, 0.122))
    cfg = sim.laser.config
    segments = sim.laser.segments.tolist()
    circles = sim.laser.circles.tolist()
    ranges = []
    for k in range(cfg.beams):
        a = yaw + cfg.angle_min + k * cfg.angle_increment
        dx, dy = math.cos(a), math.sin(a)
        best = math.inf
        for (ax, ay), (bx, by) in segments:
            ex, ey = bx - ax, by - ay
            denom = dx * ey - dy * ex
            if abs(denom) < 1e-12:
                continue
            ox, oy = ax - x, ay - y
            t = (ox * ey - oy * ex) / denom
            u = (ox * dy - oy * dx) / denom
            if t >= cfg.range_min and 0.0 <= u <= 1.0:
                best = min(best, t)
        for cx, cy, r in circles:
            fx, fy = x - cx, y - cy
            b = dx * fx + dy * fy
            disc = b * b - (fx * fx + fy * fy - r * r)
            if disc >= 0:
                t = -b - math.sqrt(disc)
                if t >= cfg.range_min:
                    best = min(best, t)
        ranges.append(best if best <= cfg.range_max else math.inf)
    return np.array(ranges)


def laser_speedup(world: World, repeats: int = 20) -> Dict[str, float]:
    """Milliseconds per scan: vectorised versus the naive baseline, and their agreement."""
    sim = Simulator(world)
    t0 = time.perf_counter()
    for _ in range(repeats):
        fast = sim.laser.true_ranges(*sim.sensor_pose((-0.064, 0.0, 0.122)))
    fast_ms = 1000 * (time.perf_counter() - t0) / repeats
    t0 = time.perf_counter()
    for _ in range(max(1, repeats // 10)):
        slow = naive_scan(sim)
    slow_ms = 1000 * (time.perf_counter() - t0) / max(1, repeats // 10)
    finite = np.isfinite(fast)
    agree = bool(np.array_equal(finite, np.isfinite(slow)) and np.allclose(fast[finite], slow[finite]))
    return {"vectorised_ms": fast_ms, "naive_ms": slow_ms, "speedup": slow_ms / fast_ms, "agree": agree}
