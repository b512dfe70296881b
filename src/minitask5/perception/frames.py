"""Is a camera frame worth using? Fresh, repeated, frozen and dark frames are told apart.

A frozen camera keeps sending its last picture with new stamps: blobs in it would be placed
from the wrong pose (false reports, repeats). A frame whose content is the same as the previous
one's is a repeat while the camera has not moved since that content first came (a still robot
legitimately sees the same picture; it holds nothing new, so it is not used for sightings) and
frozen once it has moved. A frame is dark when its mean brightness (0-255) is below
``min_brightness``: nothing, tiles included, can be seen in it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

import cv2
import numpy as np

from minitask5.common.geometry import wrap_angle
from minitask5.perception.blobs import every_nth_pixel
from minitask5.perception.camera_model import CameraPose

FRESH, REPEAT, FROZEN, DARK = "fresh", "repeat", "frozen", "dark"


@dataclass(frozen=True)
class FrameCheckConfig:
    min_brightness: float = 30.0  # mean pixel value 0-255 below which a frame is dark
    moved_distance: float = 0.1  # m the camera must move for a repeated picture to count as frozen
    moved_angle: float = 0.05  # rad, likewise for turning (small frames of far walls hide smaller moves)


class FrameCheck:
    """Remembers the latest picture's bytes and where it was first seen from."""

    def __init__(self, config: FrameCheckConfig = FrameCheckConfig()):
        self.config = config
        self._picture: Optional[bytes] = None  # a copy: comparing two costs less than hashing one
        self._seen_from: Optional[CameraPose] = None

    def check(self, pixels: np.ndarray, camera: CameraPose) -> str:
        """FRESH, REPEAT, FROZEN or DARK for an (H, W, 3) uint8 frame taken (so the stamp says) from ``camera``."""
        picture = pixels.tobytes()
        repeated = picture == self._picture
        if not repeated:
            self._picture, self._seen_from = picture, camera
        elif self._moved(camera):
            return FROZEN
        if mean_brightness(pixels) < self.config.min_brightness:
            return DARK
        return REPEAT if repeated else FRESH

    def reanchor(self, camera: CameraPose) -> None:
        """Take the current picture as seen from ``camera``: a plain view (a bare wall, the floor) can stay
        the same while the camera moves, and must not hold the robot for ever."""
        self._seen_from = camera

    def _moved(self, camera: CameraPose) -> bool:
        seen = self._seen_from
        if seen is None:
            return False
        turned = abs(wrap_angle(camera.yaw - seen.yaw))
        return math.hypot(camera.x - seen.x, camera.y - seen.y) > self.config.moved_distance or \
            turned > self.config.moved_angle


def mean_brightness(pixels: np.ndarray) -> float:
    """The mean (0-255) of every fourth pixel's channels in both directions, ``pixels[::4, ::4].mean()``: the same
    value (both are an exact integer sum over the same count), at a third of numpy's cost."""
    if pixels.ndim != 3 or pixels.shape[2] > 4:
        return float(pixels[::4, ::4].mean())
    quarter = every_nth_pixel(pixels, 4)
    return sum(cv2.sumElems(quarter)[:pixels.shape[2]]) / quarter.size
