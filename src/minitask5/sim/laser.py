"""The LDS-01 laser: a planar 360-beam scan against everything taller than the scan plane.

Beams start at ``range_min`` (a hit nearer than that is not seen, as Gazebo's ray sensor
does); a beam with no return within ``range_max`` reads ``inf`` (or 0.0, like some drivers).
Angles are radians counter-clockwise from the laser's +x axis, ranges metres.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from minitask5.robot import WAFFLE
from minitask5.sim.raycast import first_hits, unit_vectors
from minitask5.sim.scene import Scene


@dataclass(frozen=True)
class LaserConfig:
    """LDS-01 numbers: beams, range limits (m), Gaussian range noise (m), no-return reading."""

    beams: int = 360
    angle_min: float = 0.0
    range_min: float = 0.12
    range_max: float = 3.5
    noise_std: float = 0.01
    no_return_zero: bool = False
    scan_height: float = WAFFLE.scan_height

    @property
    def angle_increment(self) -> float:
        return 2.0 * math.pi / self.beams

    @property
    def angle_max(self) -> float:
        return self.angle_min + self.angle_increment * (self.beams - 1)


class Laser:
    """Casts scans in a :class:`Scene` for a laser pose in ``map``."""

    def __init__(self, scene: Scene, config: LaserConfig):
        self.config = config
        self.segments, _ = scene.segments(config.scan_height)
        self.circles, _ = scene.circles_taller_than(config.scan_height)
        self.beam_angles = config.angle_min + config.angle_increment * np.arange(config.beams)

    def true_ranges(self, x: float, y: float, yaw: float) -> np.ndarray:
        """Noise-free distances (m) to the first hit of each beam; ``inf`` where nothing is in range."""
        origin = np.array([x, y], dtype=float)
        directions = unit_vectors(self.beam_angles + yaw)
        distances, _ = first_hits(origin, directions, self.segments, self.circles, self.config.range_min)
        distances[distances > self.config.range_max] = np.inf
        return distances

    def scan(self, x: float, y: float, yaw: float, rng: np.random.Generator) -> np.ndarray:
        """A noisy scan (float32 ranges, m) as the driver would publish it."""
        ranges = self.true_ranges(x, y, yaw)
        hit = np.isfinite(ranges)
        if self.config.noise_std > 0:
            ranges[hit] += rng.normal(0.0, self.config.noise_std, int(hit.sum()))
            ranges[hit] = np.clip(ranges[hit], self.config.range_min, self.config.range_max)
        ranges[~hit] = 0.0 if self.config.no_return_zero else np.inf
        return ranges.astype(np.float32)
