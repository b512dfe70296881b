"""The LDS-01 laser: a planar 360-beam scan against everything taller than the scan plane.

Beams start at ``range_min`` (a hit nearer than that is not seen, as Gazebo's ray sensor
does); a beam with no return within ``range_max`` reads ``inf`` (or 0.0, as the real LDS-01's
driver sends it). Gazebo's defaults: Gaussian noise of fixed spread, every hit returned. A real
LDS-01 is noisier with range (its data sheet: +-15 mm below 0.5 m, +-3.5 % beyond) and loses
returns, more on dark surfaces far away and at grazing angles: ``noise_relative`` and the three
dropout shares model that; a lost return reads as no return. Angles are radians counter-clockwise
from the laser's +x axis, ranges metres.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Tuple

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
    noise_relative: float = 0.0  # noise std as a share of the range, where larger than noise_std
    no_return_zero: bool = False
    dropout: float = 0.0  # share of returns lost on any surface
    dark_dropout: float = 0.0  # extra share lost on a black surface at range_max (x (1 - reflectance) (r/max)^2)
    grazing_dropout: float = 0.0  # extra share lost at grazing incidence (from 0 at 60 deg to this at 90 deg)
    scan_height: float = WAFFLE.scan_height

    @property
    def angle_increment(self) -> float:
        return 2.0 * math.pi / self.beams

    @property
    def angle_max(self) -> float:
        return self.angle_min + self.angle_increment * (self.beams - 1)


GRAZING_START = math.radians(60.0)  # incidence beyond which returns start to be lost
RANGE_MARGIN = 1e-6  # m: segments farther than range_max by more than this are left out of the ray casts


def reflectance(colors: np.ndarray) -> np.ndarray:
    """Luminance (0 black .. 1 white) of linear RGB ``colors`` (N, 3)."""
    return np.asarray(colors, dtype=float).reshape(-1, 3) @ np.array([0.2126, 0.7152, 0.0722])


class Laser:
    """Casts scans in a :class:`Scene` for a laser pose in ``map``."""

    def __init__(self, scene: Scene, config: LaserConfig):
        self.config = config
        self.segments, box_of_segment = scene.segments(config.scan_height)
        self.circles, circle_index = scene.circles_taller_than(config.scan_height)
        self.beam_angles = config.angle_min + config.angle_increment * np.arange(config.beams)
        # per shape (segments, then circles): how much light it sends back, and unit normals of segments
        self.reflectance = np.concatenate([reflectance(scene.box_colors[box_of_segment]),
                                           reflectance(scene.circle_colors[circle_index])])
        edges = self.segments[:, 1] - self.segments[:, 0]
        self.segment_normals = np.stack([-edges[:, 1], edges[:, 0]], axis=1) / np.maximum(
            np.hypot(edges[:, 0], edges[:, 1]), 1e-12)[:, None]
        self.open_beams = np.zeros(config.beams, dtype=bool)  # the last scan's beams with nothing within range

    def true_hits(self, x: float, y: float, yaw: float) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Noise-free distances (m) to the first hit of each beam (``inf`` where nothing is in range), the
        shape hit (index into segments then circles; -1 for none) and the beams' directions (N, 2)."""
        origin = np.array([x, y], dtype=float)
        directions = unit_vectors(self.beam_angles + yaw)
        near = np.flatnonzero(_segment_distances(origin, self.segments) <= self.config.range_max + RANGE_MARGIN)
        distances, which = first_hits(origin, directions, self.segments[near], self.circles, self.config.range_min)
        shapes = np.concatenate([near, len(self.segments) + np.arange(len(self.circles))])
        which = shapes[which] if shapes.size else which  # the segments out of range have no hit within it
        missed = distances > self.config.range_max
        distances[missed] = np.inf
        which = np.where(missed, -1, which)
        return distances, which, directions

    def true_ranges(self, x: float, y: float, yaw: float) -> np.ndarray:
        """Noise-free distances (m) to the first hit of each beam; ``inf`` where nothing is in range."""
        return self.true_hits(x, y, yaw)[0]

    def scan(self, x: float, y: float, yaw: float, rng: np.random.Generator) -> np.ndarray:
        """A noisy scan (float32 ranges, m) as the driver would publish it; :attr:`open_beams` says which beams
        truly had nothing within range_max (a lost return is not one)."""
        cfg = self.config
        ranges, which, directions = self.true_hits(x, y, yaw)
        hit = np.isfinite(ranges)
        self.open_beams = ~hit
        spread = np.maximum(cfg.noise_std, cfg.noise_relative * ranges[hit])
        if np.any(spread > 0):
            ranges[hit] += rng.normal(0.0, 1.0, int(hit.sum())) * spread
            ranges[hit] = np.clip(ranges[hit], cfg.range_min, cfg.range_max)
        if cfg.dropout > 0 or cfg.dark_dropout > 0 or cfg.grazing_dropout > 0:
            lost = np.zeros_like(hit)
            lost[hit] = rng.random(int(hit.sum())) < self._loss_share(np.array([x, y]), ranges[hit], which[hit],
                                                                      directions[hit])
            hit &= ~lost
        ranges[~hit] = 0.0 if cfg.no_return_zero else np.inf
        return ranges.astype(np.float32)

    def _loss_share(self, origin: np.ndarray, ranges: np.ndarray, which: np.ndarray,
                    directions: np.ndarray) -> np.ndarray:
        """Chance (0..1) that each hit beam's return is lost: any surface, dark and far, grazing."""
        cfg = self.config
        dark = (1.0 - self.reflectance[which]) * (ranges / cfg.range_max) ** 2
        normals = np.zeros_like(directions)
        on_segment = which < len(self.segments)
        normals[on_segment] = self.segment_normals[which[on_segment]]
        circle = which[~on_segment] - len(self.segments)
        rim = origin + directions[~on_segment] * ranges[~on_segment, None] - self.circles[circle, :2]
        normals[~on_segment] = rim / np.maximum(np.hypot(rim[:, 0], rim[:, 1]), 1e-12)[:, None]
        incidence = np.arccos(np.clip(np.abs(np.sum(directions * normals, axis=1)), 0.0, 1.0))
        grazing = np.clip((incidence - GRAZING_START) / (math.pi / 2 - GRAZING_START), 0.0, 1.0)
        return np.clip(cfg.dropout + cfg.dark_dropout * dark + cfg.grazing_dropout * grazing, 0.0, 1.0)


def _segment_distances(point: np.ndarray, segments: np.ndarray) -> np.ndarray:
    """Distance (m) from ``point`` (2,) to each of ``segments`` (S, 2, 2)."""
    a, edge = segments[:, 0], segments[:, 1] - segments[:, 0]
    length2 = np.maximum(np.sum(edge * edge, axis=1), 1e-18)
    t = np.clip(np.sum((point - a) * edge, axis=1) / length2, 0.0, 1.0)
    return np.hypot(*(a + edge * t[:, None] - point).T)
