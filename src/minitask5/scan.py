"""Laser scans as the sensor_msgs/LaserScan spec defines them, turned into points.

A reading is a hit when finite and inside [range_min, range_max]; ``+inf`` is "no return"
(free up to the maximum range) when it comes in a run of at least ``MIN_NO_RETURN_RUN``
neighbouring beams: a lone +inf between hits is a dropout (a dark or shiny spot, a glitch), and
taking it as open space would clear the map through a wall. NaN, values below ``range_min``
and other out-of-range values carry no information.

Real drivers differ on "no return": Gazebo's ray sensor sends +inf, while the TurtleBot3's
LDS-01 driver (hls_lfcd_lds_driver) sends 0.0, for no return as for a dark or shiny surface.
With ``zero_no_return`` a 0.0 is read exactly as +inf is (runs of them are no return, a lone one
is a dropout); :func:`zero_means_no_return` decides it for a scan (``auto``: a scan that holds
0.0, a value below any real range_min, comes from such a driver). Points are in the laser's
frame (m).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np


@dataclass(frozen=True)
class ScanPoints:
    """Classified beams: hit points (N, 2) m, their ranges (N,) m, and the angles (M,) rad of no-return beams."""

    hits: np.ndarray
    hit_ranges: np.ndarray
    hit_angles: np.ndarray
    no_return_angles: np.ndarray


def scan_problem(count: int, angle_min: float, angle_max: float, angle_increment: float, range_min: float,
                 range_max: float) -> Optional[str]:
    """What is wrong with a LaserScan's layout (naming the fields), or None when it can be used.

    ``count`` is len(ranges). The spec says the beams run from angle_min to angle_max in steps of
    angle_increment; one beam more or less is allowed (drivers differ on the end beam).
    """
    numbers = {"angle_min": angle_min, "angle_max": angle_max, "angle_increment": angle_increment,
               "range_min": range_min, "range_max": range_max}
    bad = [name for name, value in numbers.items() if not math.isfinite(value)]
    if bad:
        return f"{', '.join(bad)} not finite"
    if count == 0:
        return "no ranges"
    if angle_increment == 0.0:
        return "angle_increment is 0"
    if not 0.0 <= range_min < range_max:
        return f"range_min {range_min} and range_max {range_max} are not 0 <= range_min < range_max"
    expected = (angle_max - angle_min) / angle_increment + 1.0
    if expected < 1.0 or abs(count - expected) > 1.5:
        return (f"{count} ranges, but angle_min {angle_min:.4f}, angle_max {angle_max:.4f} and angle_increment "
                f"{angle_increment:.5f} make {expected:.0f}")
    return None


MIN_NO_RETURN_RUN = 3  # beams: shorter runs of +inf are dropouts
NO_RETURN_ZERO_MODES = ("auto", "true", "false")


def zero_means_no_return(ranges: np.ndarray, mode: str) -> bool:
    """Whether a scan's 0.0 readings mean "no return": ``true``, ``false``, or ``auto`` (the scan holds a 0.0)."""
    if mode not in NO_RETURN_ZERO_MODES:
        raise ValueError(f"no_return_zero must be one of {', '.join(NO_RETURN_ZERO_MODES)}, got {mode!r}")
    if mode == "auto":
        return bool(np.any(np.asarray(ranges) == 0.0))
    return mode == "true"


def runs_at_least(mask: np.ndarray, length: int) -> np.ndarray:
    """The True elements of the 1-D ``mask`` that lie in runs of at least ``length`` in a row."""
    if length <= 1 or mask.size == 0:
        return mask.copy()
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    keep = np.zeros(mask.size + 1, dtype=np.int32)
    long_runs = ends - starts >= length
    np.add.at(keep, starts[long_runs], 1)
    np.add.at(keep, ends[long_runs], -1)
    return np.cumsum(keep[:-1]) > 0


def classify_scan(ranges: np.ndarray, angle_min: float, angle_increment: float, range_min: float,
                  range_max: float, beams: int = 0, zero_no_return: bool = False) -> ScanPoints:
    """Split a scan's readings into hits, no-returns and ignored readings (see module doc).

    ``beams`` > 0 keeps only that many evenly spaced beams, the first at ``angle_min`` (the
    original design read 16); whether a kept +inf is a dropout is still judged on its neighbours
    in the full scan. ``zero_no_return``: a 0.0 reading is read as +inf (an LDS-01's no return).
    """
    readings = np.asarray(ranges, dtype=float)
    angles = angle_min + angle_increment * np.arange(readings.size)
    with np.errstate(invalid="ignore"):
        hit = np.isfinite(readings) & (readings >= range_min) & (readings <= range_max)
    silent = np.isposinf(readings)
    if zero_no_return:
        silent |= readings == 0.0
    no_return = runs_at_least(silent, MIN_NO_RETURN_RUN)
    if 0 < beams < readings.size:
        kept = np.zeros(readings.size, dtype=bool)
        kept[np.floor(np.arange(beams) * (readings.size / beams)).astype(int)] = True
        hit &= kept
        no_return &= kept
    r, a = readings[hit], angles[hit]
    return ScanPoints(hits=np.stack([r * np.cos(a), r * np.sin(a)], axis=1), hit_ranges=r, hit_angles=a,
                      no_return_angles=angles[no_return])


def blind_scan(points: ScanPoints, count: int) -> Optional[str]:
    """Why a well-formed scan of ``count`` beams still shows nothing (naming it), or None.

    No beam with a range (all 0, NaN or below range_min) is a laser that sees nothing; every beam
    "no return" (+inf, or 0.0 from a driver that sends 0.0 for it) means nothing within range all
    round, which a failing driver also sends and which would clear the whole neighbourhood: neither
    is driven on.
    """
    if count == 0 or points.hits.shape[0] > 0:
        return None
    if points.no_return_angles.size == count:
        return f"all {count} ranges are no return (+inf, or 0.0 read as no return)"
    if points.no_return_angles.size == 0:
        return f"none of the {count} ranges is a reading (all 0, NaN or below range_min)"
    return None


def transform_points(points: np.ndarray, x: float, y: float, yaw: float) -> np.ndarray:
    """``points`` (N, 2) given in a frame at pose (x, y, yaw) of the target frame, in the target frame."""
    c, s = np.cos(yaw), np.sin(yaw)
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    return np.stack([x + c * pts[:, 0] - s * pts[:, 1], y + s * pts[:, 0] + c * pts[:, 1]], axis=1)


def inverse_pose(x: float, y: float, yaw: float) -> tuple:
    """The pose of the parent frame in a child frame at (x, y, yaw)."""
    c, s = np.cos(yaw), np.sin(yaw)
    return float(-c * x - s * y), float(s * x - c * y), float(-yaw)


def compose(a: tuple, b: tuple) -> tuple:
    """Pose ``b`` (given in frame ``a``) expressed in ``a``'s parent: a * b."""
    ax, ay, ayaw = a
    bx, by, byaw = b
    c, s = np.cos(ayaw), np.sin(ayaw)
    yaw = ayaw + byaw
    return float(ax + c * bx - s * by), float(ay + s * bx + c * by), float(np.arctan2(np.sin(yaw), np.cos(yaw)))


FRONT_HALF_ANGLE = math.radians(25)  # rad each side of straight ahead: the front sector of every node
BACK_HALF_ANGLE = math.radians(30)  # rad each side of straight behind


@dataclass(frozen=True)
class Sectors:
    """What one scan says around the robot (m): nearest hit ahead and behind, mean clearance left and right."""

    front: float
    back: float
    left: float
    right: float


def sectors(angles: np.ndarray, ranges: np.ndarray, limit: float) -> Sectors:
    """Sectors of hits at ``angles`` (rad, laser frame, any wrap) and ``ranges`` (m); ``limit`` (m, the scan's
    range_max) where a sector holds no hit. Left and right are the quarter circles beside straight ahead."""
    angles = np.arctan2(np.sin(angles), np.cos(angles))
    front = ranges[np.abs(angles) < FRONT_HALF_ANGLE]
    back = ranges[np.abs(angles) > math.pi - BACK_HALF_ANGLE]
    left = ranges[(angles > 0) & (angles < math.pi / 2)]
    right = ranges[(angles < 0) & (angles > -math.pi / 2)]
    return Sectors(front=float(front.min()) if front.size else limit,
                   back=float(back.min()) if back.size else limit,
                   left=float(left.mean()) if left.size else limit,
                   right=float(right.mean()) if right.size else limit)
