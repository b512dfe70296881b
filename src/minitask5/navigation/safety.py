"""The last check before every command: would the footprint touch anything the laser sees, or a tile?

Obstacle points are in the robot's base_footprint frame (m). A command (v, w) is rolled
forward as an arc over ``horizon`` seconds, sampled every ``step`` seconds, and the waffle
rectangle (grown by ``margin``) is tested against the points at every sampled pose. A body that is
already nearer something than the margins (turned in beside a wall's end) may still make a slow move
that takes it no nearer to anything: stopping there would leave it wedged for good.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import List, Optional, Tuple

import numpy as np

from minitask5.robot import WAFFLE


STEER_OFFSETS = (0.15, 0.3)  # rad/s tried either side of the asked turn when driving on as asked is blocked
CRAWL_TURN_SHARES = (0.5, 0.25, 0.0)  # shares of the asked turn tried in the crawl, after the asked one
EASE_TURN = 0.4  # rad/s of a turn on the spot that takes a body inside the margins no nearer to anything
EASE_TOLERANCE = 0.001  # m a move that eases may lose of the clearance it starts with (float and arc sampling)
SQUEEZE_LOOKAHEAD = 0.25  # m of travel a crawl is checked over: about a body length


@dataclass(frozen=True)
class SafetyConfig:
    """How far ahead (s) and how closely (m) commands are checked."""

    horizon: float = 1.0  # s
    step: float = 0.1  # s
    margin: float = 0.03  # m added around the footprint
    min_horizon_distance: float = 0.08  # m: a slow command is still checked at least this far ahead
    squeeze_margin: float = 0.01  # m kept round the footprint when crawling through a passage too narrow for margin
    squeeze_speed: float = 0.06  # m/s at most while crawling with squeeze_margin (0: never crawl)


def arc_poses(v: float, w: float, horizon: float, step: float, min_distance: float) -> np.ndarray:
    """Poses (K, 3: x, y, yaw) along the arc of (v, w) from the origin, including the start."""
    duration = horizon
    if abs(v) > 1e-6:
        duration = max(horizon, min_distance / abs(v))
    t = np.arange(0.0, duration + 1e-9, step)
    yaw = w * t
    if abs(w) < 1e-6:
        return np.stack([v * t, np.zeros_like(t), yaw], axis=1)
    return np.stack([v / w * np.sin(yaw), v / w * (1.0 - np.cos(yaw)), yaw], axis=1)


def footprint_hits(points: np.ndarray, poses: np.ndarray, margin: float) -> bool:
    """Whether any of ``points`` (N, 2) lies inside the footprint at any of ``poses`` (K, 3)."""
    if points.shape[0] == 0:
        return False
    half_x = WAFFLE.length / 2.0 + margin
    half_y = WAFFLE.width / 2.0 + margin
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    centre_x = poses[:, 0] + WAFFLE.footprint_center_x * c
    centre_y = poses[:, 1] + WAFFLE.footprint_center_x * s
    dx = points[None, :, 0] - centre_x[:, None]
    dy = points[None, :, 1] - centre_y[:, None]
    u = c[:, None] * dx + s[:, None] * dy
    v = -s[:, None] * dx + c[:, None] * dy
    return bool(np.any((np.abs(u) <= half_x) & (np.abs(v) <= half_y)))


def footprint_clearance(points: np.ndarray, poses: np.ndarray) -> np.ndarray:
    """For each of ``poses`` (K, 3), the largest margin (m) the footprint could be grown by, as a rectangle,
    with none of ``points`` (N, 2) inside it (negative: a point is inside the bare footprint; inf: no points)."""
    if points.shape[0] == 0:
        return np.full(len(poses), np.inf)
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    dx = points[None, :, 0] - (poses[:, 0] + WAFFLE.footprint_center_x * c)[:, None]
    dy = points[None, :, 1] - (poses[:, 1] + WAFFLE.footprint_center_x * s)[:, None]
    u = np.abs(c[:, None] * dx + s[:, None] * dy) - WAFFLE.length / 2.0
    v = np.abs(-s[:, None] * dx + c[:, None] * dy) - WAFFLE.width / 2.0
    return np.min(np.maximum(u, v), axis=1)


def eases(points: np.ndarray, v: float, w: float, config: SafetyConfig) -> bool:
    """Whether (v, w) held for the horizon never takes the footprint nearer to the nearest point than it is now,
    and never onto one."""
    clearance = footprint_clearance(points, arc_poses(v, w, config.horizon, config.step,
                                                      config.min_horizon_distance))
    return bool(clearance[0] > 0.0 and np.min(clearance[1:]) >= clearance[0] - EASE_TOLERANCE)


def is_safe(points: np.ndarray, v: float, w: float, config: SafetyConfig = SafetyConfig()) -> bool:
    """Whether driving (v, w) for the horizon keeps the footprint off every point."""
    poses = arc_poses(v, w, config.horizon, config.step, config.min_horizon_distance)
    return not footprint_hits(points, poses[1:] if len(poses) > 1 else poses, config.margin)


def safe_command(points: np.ndarray, v: float, w: float, config: SafetyConfig = SafetyConfig()
                 ) -> Tuple[float, float, bool]:
    """The first safe command among (v, w), slower versions of it, half speed steered away from the nearest
    point, a crawl with the squeeze margin (on the same arc, then steered), turning only, and stopping.

    Steering lets a body that drifted near a wall edge away from it instead of stopping there; the crawl takes
    it through a passage narrower than the footprint plus twice the margin (a 0.45 m one leaves 0.07 m a side):
    at ``squeeze_speed`` the scan is at most a centimetre old, and a wall nearer than ``squeeze_margin`` still
    stops it. Returns (v, w, limited): ``limited`` says the command was changed to stay safe.
    """
    for cv, cw in ((v, w), (0.5 * v, 0.5 * w), (0.25 * v, 0.25 * w)):
        if (cv != 0.0 or cw != 0.0) and is_safe(points, cv, cw, config):
            return cv, cw, (cv, cw) != (v, w)
    if v != 0.0:
        for cw in steered(points, 0.5 * w, v):
            if is_safe(points, 0.5 * v, cw, config):
                return 0.5 * v, cw, True
    crawl = crawl_command(points, v, w, config)
    if crawl is not None:
        return crawl[0], crawl[1], True
    if w != 0.0 and is_safe(points, 0.0, w, config):
        return 0.0, w, v != 0.0
    easing = easing_command(points, v, w, config)
    if easing is not None:
        return easing[0], easing[1], True
    return 0.0, 0.0, (v, w) != (0.0, 0.0)


def easing_command(points: np.ndarray, v: float, w: float, config: SafetyConfig) -> Optional[Tuple[float, float]]:
    """For a body already inside the margins: the crawl (as asked, then steered) or, failing that, a turn on the
    spot (away from the nearest point first) that takes it no nearer to anything; None when there is none."""
    if config.squeeze_speed <= 0.0 or (v == 0.0 and w == 0.0) or \
            footprint_clearance(points, np.zeros((1, 3)))[0] >= config.margin:
        return None  # outside the margins, the checks above decide alone
    candidates = crawls(points, v, w, config) if v != 0.0 else []
    away = turn_away(points, 0.0)
    candidates += [(0.0, EASE_TURN * away), (0.0, -EASE_TURN * away)]
    if v > 0.0:  # last, straight back the way it came: a body that crept in at an angle to a wall backs off it
        candidates.append((-config.squeeze_speed, 0.0))  # (every turn swings a corner in)
    return next(((cv, cw) for cv, cw in candidates if eases(points, cv, cw, config)), None)


def steered(points: np.ndarray, w: float, v: float) -> Tuple[float, ...]:
    """Turn rates (rad/s) beside ``w``, nearest first, each pair ordered to turn away from the point nearest
    the body's centre first, for a robot driving at ``v``. When ``w`` itself turns away from that point, none
    of them turns toward it: beside a wall, whose nearness forbids turning away (the rear swings in), a steer
    toward it was the only safe one, and taken cycle after cycle it ratcheted the body onto the wall."""
    away = turn_away(points, v)
    rates = tuple(w + away * sign * offset for offset in STEER_OFFSETS for sign in (1.0, -1.0))
    if w * away > 0.0:
        rates = tuple(rate for rate in rates if rate * away >= 0.0)
    return rates


def turn_away(points: np.ndarray, v: float) -> float:
    """+1 (left) or -1 (right): the turn that takes a robot driving at ``v`` (backing: v < 0; on the spot: 0,
    as forward) away from the point nearest the body's centre (left when there is none)."""
    away = 1.0
    if points.shape[0]:
        centre = np.array([WAFFLE.footprint_center_x, 0.0])
        nearest = points[int(np.argmin(np.hypot(*(points - centre).T)))]
        away = -1.0 if nearest[1] > 0.0 else 1.0
    return -away if v < 0.0 else away


def crawl_command(points: np.ndarray, v: float, w: float, config: SafetyConfig) -> Optional[Tuple[float, float]]:
    """(v, w) slowed to ``squeeze_speed`` on the same arc, else steered, if safe with ``squeeze_margin`` over
    ``SQUEEZE_LOOKAHEAD`` of travel; else None. Checked over a second only, a crawl angled at a wall crept on
    until no turn was left (each swings a corner in) and the body stood wedged there (hard_11)."""
    if v == 0.0 or config.squeeze_speed <= 0.0 or config.squeeze_margin >= config.margin:
        return None
    tight = replace(config, margin=config.squeeze_margin,
                    horizon=max(config.horizon, SQUEEZE_LOOKAHEAD / config.squeeze_speed))
    return next(((cv, cw) for cv, cw in crawls(points, v, w, config) if is_safe(points, cv, cw, tight)), None)


def crawls(points: np.ndarray, v: float, w: float, config: SafetyConfig) -> List[Tuple[float, float]]:
    """(v, w) (v != 0) slowed to ``squeeze_speed`` on the same arc, then on gentler arcs the same way round down
    to straight on, then the same speed steered (see :func:`steered`): the crawls to try, in order. A gentle arc
    is how a body close beside a wall turns away from it: its rear, behind the axle, swings toward the wall by
    about the turn times 0.2 m, and on an arc of radius R it has moved off again after 0.2 m of travel."""
    scale = min(1.0, config.squeeze_speed / abs(v))
    gentler = tuple(w * scale * share for share in CRAWL_TURN_SHARES) if w != 0.0 else ()
    return [(v * scale, cw) for cw in (w * scale,) + gentler + steered(points, w * scale, v)]
