"""Path following: pure pursuit with rotate-in-place, slow-downs near obstacles and the goal.

Poses are (x, y, yaw) in the path's frame (m, rad); commands are body velocities (m/s, rad/s).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np

from minitask5.common.geometry import wrap_angle
from minitask5.robot import WAFFLE


@dataclass(frozen=True)
class ControllerConfig:
    """Speeds (m/s, rad/s), distances (m) and gains of the path follower."""

    max_linear: float = 0.24  # m/s, a little under the waffle's 0.26
    max_angular: float = 1.6  # rad/s
    min_linear: float = 0.05  # m/s while following
    lookahead: float = 0.35  # m
    rotate_in_place_angle: float = 0.9  # rad: turn on the spot when the path is further off than this
    heading_gain: float = 2.0  # rad/s per rad when turning on the spot
    slow_clearance: float = 0.45  # m: below this clearance ahead, speed falls linearly
    stop_clearance: float = 0.2  # m: clearance at which speed reaches min_linear
    goal_slowdown: float = 0.5  # m: speed falls linearly within this distance of the goal
    reverse_linear: float = 0.1  # m/s when backing along the path where there is no room to turn
    decel: float = 0.8  # m/s^2 assumed for braking


def closest_index(path: np.ndarray, x: float, y: float, start: int = 0, window: int = 60) -> int:
    """Index of the path point nearest (x, y), searching forward from ``start`` within ``window`` points."""
    end = min(len(path), start + window)
    segment = path[start:end]
    return start + int(np.argmin(np.hypot(segment[:, 0] - x, segment[:, 1] - y)))


def lookahead_point(path: np.ndarray, x: float, y: float, index: int, distance: float) -> np.ndarray:
    """The first path point after ``index`` at least ``distance`` from (x, y), or the path's end."""
    rest = path[index:]
    far = np.flatnonzero(np.hypot(rest[:, 0] - x, rest[:, 1] - y) >= distance)
    return rest[far[0]] if far.size else path[-1]


def path_heading_error(path: np.ndarray, pose: Tuple[float, float, float], index: int,
                       config: ControllerConfig = ControllerConfig()) -> float:
    """Angle (rad, -pi..pi) from the robot's heading to its lookahead point on ``path``."""
    x, y, yaw = pose
    target = lookahead_point(path, x, y, index, config.lookahead)
    return wrap_angle(math.atan2(target[1] - y, target[0] - x) - yaw)


def follow(path: np.ndarray, pose: Tuple[float, float, float], index: int, clearance: float,
           remaining: float, config: ControllerConfig = ControllerConfig()) -> Tuple[float, float]:
    """Command (v, w) toward the lookahead point of ``path`` from ``pose``.

    ``index`` is the nearest path point, ``clearance`` (m) the free distance ahead seen by the
    laser, ``remaining`` (m) the path length left to the goal.
    """
    x, y, yaw = pose
    target = lookahead_point(path, x, y, index, config.lookahead)
    heading_error = path_heading_error(path, pose, index, config)
    if abs(heading_error) > config.rotate_in_place_angle:
        return 0.0, float(np.clip(config.heading_gain * heading_error, -config.max_angular, config.max_angular))
    span = max(config.slow_clearance - config.stop_clearance, 1e-6)
    clearance_scale = float(np.clip((clearance - config.stop_clearance) / span, 0.0, 1.0))
    goal_scale = min(1.0, remaining / config.goal_slowdown)
    v = config.min_linear + (config.max_linear - config.min_linear) * min(clearance_scale, goal_scale)
    v = min(v, math.sqrt(2.0 * config.decel * max(remaining, 0.0)) + config.min_linear)
    v *= max(0.0, math.cos(heading_error))  # turn more, drive less
    distance = max(math.hypot(target[0] - x, target[1] - y), 1e-6)
    w = v * 2.0 * math.sin(heading_error) / distance
    if abs(w) > config.max_angular:
        v *= config.max_angular / abs(w)
        w = math.copysign(config.max_angular, w)
    return float(min(v, WAFFLE.max_linear_speed)), float(w)


def follow_reverse(path: np.ndarray, pose: Tuple[float, float, float], index: int,
                   config: ControllerConfig = ControllerConfig()) -> Optional[Tuple[float, float]]:
    """Command (v < 0, w) that backs along ``path`` (pure pursuit with the rear as the front), or None
    when the path does not lie behind the robot closely enough for backing to follow it."""
    x, y, yaw = pose
    target = lookahead_point(path, x, y, index, config.lookahead)
    heading_error = wrap_angle(math.atan2(target[1] - y, target[0] - x) - (yaw + math.pi))
    if abs(heading_error) > config.rotate_in_place_angle:
        return None
    speed = config.reverse_linear * max(0.0, math.cos(heading_error))
    distance = max(math.hypot(target[0] - x, target[1] - y), 1e-6)
    w = float(np.clip(speed * 2.0 * math.sin(heading_error) / distance, -config.max_angular, config.max_angular))
    return -speed, w


def turn_to(yaw: float, target_yaw: float, config: ControllerConfig = ControllerConfig()) -> Tuple[float, float]:
    """Command that turns on the spot toward ``target_yaw`` (rad)."""
    error = wrap_angle(target_yaw - yaw)
    w = float(np.clip(config.heading_gain * error, -config.max_angular, config.max_angular))
    if abs(w) < 0.25:
        w = math.copysign(0.25, error)
    return 0.0, w
