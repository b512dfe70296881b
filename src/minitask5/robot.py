"""TurtleBot3 waffle dimensions and sensor mounting, from turtlebot3_description.

Frames follow REP-105: ``base_footprint`` on the floor under the wheel axle,
``base_link`` 0.010 m above it. All lengths in metres, angles in radians.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Tuple

from minitask5.common.geometry import Polygon, rectangle


@dataclass(frozen=True)
class WaffleModel:
    """Kinematic limits, footprint and sensor poses of a TurtleBot3 waffle."""

    max_linear_speed: float = 0.26  # m/s
    max_angular_speed: float = 1.82  # rad/s
    length: float = 0.281  # m, along base_footprint x
    width: float = 0.306  # m, along base_footprint y
    footprint_center_x: float = -0.064  # m: the body is centred on the laser, behind the axle
    base_link_z: float = 0.010  # m above base_footprint
    scan_xyz: Tuple[float, float, float] = (-0.064, 0.0, 0.122)  # base_scan in base_link
    camera_xyz: Tuple[float, float, float] = (0.069, -0.047, 0.107)  # camera_rgb_frame in base_link
    camera_hfov: float = 1.085  # rad, horizontal field of view of the RealSense R200 colour camera

    @property
    def scan_height(self) -> float:
        """Height of the laser's scan plane above the floor (m)."""
        return self.base_link_z + self.scan_xyz[2]

    @property
    def camera_height(self) -> float:
        """Height of the camera's optical centre above the floor (m)."""
        return self.base_link_z + self.camera_xyz[2]

    def footprint(self, x: float = 0.0, y: float = 0.0, yaw: float = 0.0) -> Polygon:
        """The body rectangle with base_footprint at (x, y, yaw) in the parent frame."""
        cx = x + self.footprint_center_x * math.cos(yaw)
        cy = y + self.footprint_center_x * math.sin(yaw)
        return rectangle((cx, cy), (self.length, self.width), yaw)


WAFFLE = WaffleModel()
FOOTPRINT_PADDING = 0.01  # m round the footprint, as config/move_base's footprint_padding
# m: the closest a planner lets the centre come to an obstacle's edge: move_base's inscribed radius for the waffle
# (half its width plus the padding), so that a straight passage of 0.45 m stays open on a 0.05 m grid however its
# walls fall on the cells (the centre cell then lies at least 0.175 m from both)
INSCRIBED_RADIUS = round(WAFFLE.width / 2.0 + FOOTPRINT_PADDING, 3)
