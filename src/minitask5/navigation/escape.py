"""A way out of a tight spot: the short drive that best frees the body to turn on the spot.

A waffle turning on the spot sweeps a disc round base_footprint whose radius is the distance to
its farthest corner (``TURN_RADIUS``, 0.255 m), larger than its half width (0.153 m): in a pocket
it can drive into (straight, or on a gentle arc) it may be unable to turn round, and neither
turning nor backing straight off frees it when a corner of the body is near a box or a wall.
:func:`best_escape` rolls a fan of short arcs, forward and backward, and small turns on the
spot, two in a row, checks each one's swept footprint against the points the laser sees (and tile
cells), and picks the first drive of the pair that ends where the most room to turn is. Points
and poses in base_footprint (m, rad), speeds in m/s and rad/s.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import List, Optional, Tuple

import numpy as np

from minitask5.navigation.safety import footprint_hits
from minitask5.robot import WAFFLE

TURN_RADIUS = math.hypot(abs(WAFFLE.footprint_center_x) + WAFFLE.length / 2.0, WAFFLE.width / 2.0)  # m


@dataclass(frozen=True)
class EscapeConfig:
    """The drives tried (m, 1/m, rad, m/s, rad/s) and the clearance kept while driving them (m)."""

    distances: Tuple[float, ...] = (0.1, 0.2)  # m driven along each arc
    curvatures: Tuple[float, ...] = (0.0, 2.0, -2.0, 5.0, -5.0)  # 1/m (left positive)
    turns: Tuple[float, ...] = (0.5, -0.5)  # rad turned on the spot (a first step only: it frees nothing alone)
    speed: float = 0.06  # m/s
    turn_speed: float = 0.5  # rad/s
    margin: float = 0.01  # m kept round the footprint along the way (less than the safety check's: a way out)
    step: float = 0.02  # m (or rad) between the poses checked along a drive
    reach: float = 0.8  # m: points farther than this from the robot cannot matter


@dataclass(frozen=True)
class EscapeMove:
    """Drive (v, w) for ``duration`` s; ``room`` (m): the room to turn that it leads to within two moves."""

    v: float
    w: float
    duration: float
    room: float


def turn_room(points: np.ndarray, poses: np.ndarray) -> np.ndarray:
    """For each pose (K, 3), the distance (m) from base_footprint to the nearest point minus TURN_RADIUS:
    >= 0 where the body can turn on the spot there without touching anything."""
    if points.shape[0] == 0:
        return np.full(len(poses), math.inf)
    distances = np.hypot(points[None, :, 0] - poses[:, 0, None], points[None, :, 1] - poses[:, 1, None])
    return distances.min(axis=1) - TURN_RADIUS


def drive_poses(v: float, w: float, duration: float, samples: int) -> np.ndarray:
    """Poses (samples, 3) evenly along (v, w) held for ``duration`` s from the origin, start excluded."""
    t = np.linspace(duration / samples, duration, samples)
    yaw = w * t
    if abs(w) < 1e-9:
        return np.stack([v * t, np.zeros_like(t), yaw], axis=1)
    return np.stack([v / w * np.sin(yaw), v / w * (1.0 - np.cos(yaw)), yaw], axis=1)


def arc_along(direction: float, curvature: float, distance: float, step: float) -> np.ndarray:
    """Poses (K, 3) every ``step`` m of arc length along an arc of ``curvature`` (1/m) driven
    forward (``direction`` +1) or backward (-1) from the origin, the start excluded."""
    samples = max(1, int(round(distance / step)))
    return drive_poses(direction, direction * curvature, distance, samples)


def _moves(config: EscapeConfig) -> List[Tuple[float, float, float]]:
    """The (v, w, duration) drives tried."""
    moves = [(d * config.speed, d * config.speed * k, length / config.speed)
             for d in (-1.0, 1.0) for k in config.curvatures for length in config.distances]
    return moves + [(0.0, math.copysign(config.turn_speed, a), abs(a) / config.turn_speed) for a in config.turns]


def _clear_end(points: np.ndarray, move: Tuple[float, float, float], config: EscapeConfig) -> Optional[np.ndarray]:
    """The end pose (3,) of ``move`` from the origin when its swept footprint is clear, else None."""
    v, w, duration = move
    travel = max(abs(v) * duration, TURN_RADIUS * abs(w) * duration)
    poses = drive_poses(v, w, duration, max(2, int(math.ceil(travel / config.step))))
    return None if footprint_hits(points, poses, config.margin) else poses[-1]


def _seen_from(points: np.ndarray, pose: np.ndarray) -> np.ndarray:
    c, s = math.cos(pose[2]), math.sin(pose[2])
    dx, dy = points[:, 0] - pose[0], points[:, 1] - pose[1]
    return np.stack([c * dx + s * dy, -s * dx + c * dy], axis=1)


def best_escape(points: np.ndarray, config: EscapeConfig = EscapeConfig()) -> Optional[EscapeMove]:
    """The first of at most two clear drives that end with the most room to turn, or None when the body
    can turn where it stands (with the margin) or no pair leaves more room than standing still.
    ``points`` (N, 2): obstacles and tiles, base frame."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    points = points[np.hypot(points[:, 0], points[:, 1]) <= config.reach]
    here = float(turn_room(points, np.zeros((1, 3)))[0])
    if here >= config.margin:  # it can turn on the spot, keeping the margin
        return None
    moves = _moves(config)
    best: Optional[EscapeMove] = None
    for first in moves:
        end = _clear_end(points, first, config)
        if end is None:
            continue
        room = float(turn_room(points, end[None, :])[0])
        if room < 0.0:  # a second drive from there
            seen = _seen_from(points, end)
            for second in moves:
                after = _clear_end(seen, second, config)
                if after is not None:
                    room = max(room, float(turn_room(seen, after[None, :])[0]))
        if room > here + 1e-3 and (best is None or room > best.room + 1e-3):
            best = EscapeMove(first[0], first[1], first[2], room)
    return best
