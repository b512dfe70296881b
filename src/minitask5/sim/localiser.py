"""What the simulator publishes as ``map -> odom``: how well a localiser corrects odometry drift.

Modes:
- ``perfect``: every correction at once, so ``map -> base_footprint`` is the true pose.
- ``lagged``: as AMCL does it: a correction only every ``period`` s, held in between, so the
  robot's pose in ``map`` drifts with odometry for a while and then jumps back.
- ``odometry``: never corrected: ``map -> odom`` stays where odometry started (the spawn), and
  ``map`` drifts away from the world with odometry.
Poses (x, y, yaw) in metres and radians; times in sim seconds.
"""
from __future__ import annotations

from typing import Optional

from minitask5.common.geometry import Pose

MODES = ("perfect", "lagged", "odometry")


class LocaliserModel:
    def __init__(self, mode: str, spawn: Pose, period: float = 2.0):
        if mode not in MODES:
            raise ValueError(f"localisation mode must be one of {', '.join(MODES)}, got {mode!r}")
        self.mode, self.spawn, self.period = mode, spawn, period
        self._held: Pose = spawn
        self._held_at: Optional[float] = None
        self.corrections = 0

    def map_to_odom(self, now: float, true_map_to_odom: Pose) -> Pose:
        """The transform to publish at ``now`` given the one that would make the pose true."""
        if self.mode == "perfect":
            return true_map_to_odom
        if self.mode == "odometry":
            return self.spawn
        if self._held_at is None or now - self._held_at >= self.period or now < self._held_at:
            self._held, self._held_at = true_map_to_odom, now
            self.corrections += 1
        return self._held
