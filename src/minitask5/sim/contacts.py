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


class Clearance:
    """A lower bound on the gap (m) between the footprint, at any heading, and a set of boxes and circles, kept
    from the latest footprint centre where it was measured: a footprint whose centre has moved less than that
    gap since cannot touch any of them, so the exact tests are skipped (their answer would be no). The
    footprint's rectangle has half extents ``half`` (m); grown by a margin, it lies within the circle through
    its grown corners."""

    def __init__(self, boxes: OrientedBoxes, circles: np.ndarray, half: np.ndarray):
        self.boxes, self.circles, self.half = boxes, circles, half
        self._center = np.zeros(2)
        self._distance = -math.inf  # m from the stored centre to the nearest box or circle

    def clear(self, center: np.ndarray, margin: float) -> bool:
        """Whether a footprint centred at ``center`` (any heading), grown by ``margin`` m, touches nothing."""
        reach = math.hypot(self.half[0] + margin, self.half[1] + margin) + 1e-9
        if math.hypot(center[0] - self._center[0], center[1] - self._center[1]) < self._distance - reach:
            return True
        self._center, self._distance = center, self._distance_at(center)
        return self._distance > reach

    def _distance_at(self, center: np.ndarray) -> float:
        distance = math.inf
        if self.boxes.centers.shape[0]:
            d = center - self.boxes.centers
            local = np.stack([np.sum(d * self.boxes.x_axes, axis=1), np.sum(d * self.boxes.y_axes, axis=1)], axis=1)
            outside = np.maximum(np.abs(local) - self.boxes.half, 0.0)
            distance = float(np.min(np.hypot(outside[:, 0], outside[:, 1])))
        if self.circles.shape[0]:
            to_circles = np.hypot(self.circles[:, 0] - center[0], self.circles[:, 1] - center[1]) - self.circles[:, 2]
            distance = min(distance, float(np.min(to_circles)))
        return distance


class BodyContacts:
    """The footprint against a scene's solids and tiles."""

    def __init__(self, scene: Scene):
        self.scene = scene
        self._solid_boxes = OrientedBoxes.from_corners(scene.box_corners)
        self._tile_boxes = OrientedBoxes.from_corners(scene.tile_corners)
        self._half = np.array([WAFFLE.length / 2.0, WAFFLE.width / 2.0])
        self._solids_clear = Clearance(self._solid_boxes, scene.circles, self._half)
        self._tiles_clear = Clearance(self._tile_boxes, np.zeros((0, 3)), self._half)

    def solid_touched(self, x: float, y: float, yaw: float, margin: float) -> Optional[str]:
        """Name of a solid that the footprint at (x, y, yaw) overlaps (grown by ``margin`` m), else None."""
        center = _footprint_center(x, y, yaw)
        if self._solids_clear.clear(center, margin):
            return None
        boxes = rectangle_overlaps_boxes(center, self._half, yaw, self._solid_boxes, margin)
        if boxes.any():
            return self.scene.box_names[int(np.argmax(boxes))]
        circles = rectangle_overlaps_circles(center, self._half, yaw, self.scene.circles, margin)
        if circles.any():
            return self.scene.circle_names[int(np.argmax(circles))]
        return None

    def tiles_touched(self, x: float, y: float, yaw: float) -> np.ndarray:
        """Which tiles (bool per tile) the footprint at (x, y, yaw) overlaps."""
        center = _footprint_center(x, y, yaw)
        if self._tiles_clear.clear(center, 0.0):
            return np.zeros(self._tile_boxes.centers.shape[0], dtype=bool)
        return rectangle_overlaps_boxes(center, self._half, yaw, self._tile_boxes)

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
