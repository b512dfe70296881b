"""Differential-drive motion of the waffle: velocity limits, acceleration limits, a command timeout.

State is the true pose (x, y in m, yaw in rad, ``map``) and the current body velocities
(v m/s forward, w rad/s counter-clockwise). Commands are body velocities as in /cmd_vel.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from minitask5.common.geometry import wrap_angle
from minitask5.robot import WAFFLE


@dataclass(frozen=True)
class DriveLimits:
    """Limits of the drive: speeds (m/s, rad/s), accelerations (m/s^2, rad/s^2), timeout (s)."""

    max_linear: float = WAFFLE.max_linear_speed
    max_angular: float = WAFFLE.max_angular_speed
    linear_accel: float = 1.0
    angular_accel: float = 4.0
    cmd_timeout: float = 0.5


@dataclass
class BodyState:
    """Pose in ``map`` (m, rad) and body velocities (m/s, rad/s)."""

    x: float
    y: float
    yaw: float
    v: float = 0.0
    w: float = 0.0


def _approach(current: float, target: float, max_step: float) -> float:
    return current + max(-max_step, min(max_step, target - current))


def clamp(value: float, limit: float) -> float:
    """``value`` limited to [-limit, limit]."""
    return max(-limit, min(limit, value))


def ramp_velocities(state: BodyState, cmd_v: float, cmd_w: float, dt: float, limits: DriveLimits) -> None:
    """Move ``state``'s velocities toward the clamped command within the acceleration limits over ``dt`` s."""
    state.v = _approach(state.v, clamp(cmd_v, limits.max_linear), limits.linear_accel * dt)
    state.w = _approach(state.w, clamp(cmd_w, limits.max_angular), limits.angular_accel * dt)


def integrate_pose(x: float, y: float, yaw: float, v: float, w: float, dt: float) -> tuple:
    """The pose after driving at (v, w) for ``dt`` s along an exact arc (m, m, rad)."""
    if abs(w) < 1e-9:
        return x + v * dt * math.cos(yaw), y + v * dt * math.sin(yaw), yaw
    new_yaw = yaw + w * dt
    radius = v / w
    nx = x + radius * (math.sin(new_yaw) - math.sin(yaw))
    ny = y - radius * (math.cos(new_yaw) - math.cos(yaw))
    return nx, ny, wrap_angle(new_yaw)
