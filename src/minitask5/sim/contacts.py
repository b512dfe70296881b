"""What the waffle's footprint touches in a scene: solids (with a contact margin), tiles, and how far a motion
step can go before it touches a solid. Poses (x, y, yaw) of base_footprint in the map frame (m, rad)."""
from __future__ import annotations

import math
from typing import Optional, Tuple

import numpy as np

from minitask5.robot import WAFFLE
from minitask5.sim.collision import OrientedBoxes, rectangle_overlaps_boxes, rectangle_overlaps_circles
from minitask5.sim.drive import integrate_pose
from minitask5.sim.scene import Scene

CONTACT_MARGIN = 0.002  # m: a footprint this close to a solid is touching it
CONTACT_SEARCH_STEPS = 10  # bisections: a step of at most 2.6 mm is resolved to 3 um


class BodyContacts:
    """The footprint against a scene's solids and tiles."""

    def __init__(self, scene: Scene):
        self.scene = scene
        self._solid_boxes = OrientedBoxes.from_corners(scene.box_corners)
        self._tile_boxes = OrientedBoxes.from_corners(scene.tile_corners)
        self._half = np.array([WAFFLE.length / 2.0, WAFFLE.width / 2.0])

    def solid_touched(self, x: float, y: float, yaw: float, margin: float) -> Optional[str]:
        """Name of a solid that the footprint at (x, y, yaw) overlaps (grown by ``margin`` m), else None."""
        center = _footprint_center(x, y, yaw)
        boxes = rectangle_overlaps_boxes(center, self._half, yaw, self._solid_boxes, margin)
        if boxes.any():
            return self.scene.box_names[int(np.argmax(boxes))]
        circles = rectangle_overlaps_circles(center, self._half, yaw, self.scene.circles, margin)
        if circles.any():
            return self.scene.circle_names[int(np.argmax(circles))]
        return None

    def tiles_touched(self, x: float, y: float, yaw: float) -> np.ndarray:
        """Which tiles (bool per tile) the footprint at (x, y, yaw) overlaps."""
        return rectangle_overlaps_boxes(_footprint_center(x, y, yaw), self._half, yaw, self._tile_boxes)

    def free_fraction(self, start: Tuple[float, float, float], v: float, w: float,
                      dt: float) -> Tuple[float, Optional[str], bool]:
        """How much of a step of ``dt`` s at (v, w) from ``start`` (0..1) can be driven before touching a solid,
        what it touches, and whether the end pose is within the contact margin of a solid."""
        end = integrate_pose(*start, v, w, dt)
        if self.solid_touched(*end, CONTACT_MARGIN) is None:
            return 1.0, None, False
        hit = self.solid_touched(*end, 0.0)
        if hit is None:
            return 1.0, None, True
        low, high = 0.0, 1.0
        for _ in range(CONTACT_SEARCH_STEPS):
            mid = 0.5 * (low + high)
            if self.solid_touched(*integrate_pose(*start, v, w, mid * dt), 0.0) is None:
                low = mid
            else:
                high = mid
        return low, hit, True


def _footprint_center(x: float, y: float, yaw: float) -> np.ndarray:
    return np.array([x + WAFFLE.footprint_center_x * math.cos(yaw), y + WAFFLE.footprint_center_x * math.sin(yaw)])
