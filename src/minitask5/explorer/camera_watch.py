"""Whether the camera's images can be used: frozen or dark frames ignored, a camera gone blind noticed.

The mission holds the robot still while a camera that has sent images sends none usable for
``~camera_timeout`` s: tiles are seen only by the camera. Times are the node's clock (s).
"""
from __future__ import annotations

from typing import Any, Dict, Optional

import numpy as np

from minitask5.perception.camera_model import CameraPose
from minitask5.perception.frames import DARK, FRESH, FROZEN, FrameCheck, FrameCheckConfig

CAMERA_PRESENT_FRAMES = 10  # usable images before a camera counts as present (a stray frame does not)
BLIND_REANCHOR_S = 3.0  # s without a usable image after which a repeated picture is taken as seen from here


class CameraWatch:
    """The frame checks and the blind-camera clock. ``p``: the explorer's parameters (read live:
    ``camera_min_brightness`` when made, ``camera_timeout`` at every check); ``log`` as the mission's."""

    def __init__(self, p: Dict[str, Any], log: Any, topic: str):
        self.p = p
        self.log = log
        self.topic = topic
        self.frame_check = FrameCheck(FrameCheckConfig(min_brightness=p["camera_min_brightness"]))
        self.image_ok_at: Optional[float] = None  # s of the latest usable image (None: none yet)
        self.images_ok = 0  # usable images so far: a camera counts as present after CAMERA_PRESENT_FRAMES

    def fresh(self, pixels: np.ndarray, camera: CameraPose, now: float) -> bool:
        """Whether the image taken at ``camera`` holds something new (a usable frame that is no repeat)."""
        verdict = self.frame_check.check(pixels, camera)
        if verdict in (FROZEN, DARK):
            self.log.warn(f"explorer: {self.topic}: {verdict} image ignored", every=5.0)
            if self.image_ok_at is not None and now - self.image_ok_at > BLIND_REANCHOR_S:
                self.frame_check.reanchor(camera)  # stopped this long: a plain view must not hold it for ever
            return False
        self.image_ok_at = now
        self.images_ok += 1
        return verdict == FRESH

    def blind(self, now: float) -> bool:
        """Whether images came once and none usable has come for ~camera_timeout (warned, throttled)."""
        timeout = self.p["camera_timeout"]
        if self.image_ok_at is None or self.images_ok < CAMERA_PRESENT_FRAMES or timeout <= 0 or \
                now - self.image_ok_at <= timeout:
            return False
        self.log.warn(f"explorer: no usable image on {self.topic} for {now - self.image_ok_at:.1f} s: "
                      f"stopped until one comes (tiles are seen only by the camera)", every=5.0)
        return True
