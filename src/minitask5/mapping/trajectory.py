"""A timed sequence of planar poses, interpolated at any time (for pairing scans with odometry).

Positions are interpolated linearly and headings along the shorter arc. Times are seconds;
a query outside the recorded span (beyond ``max_gap`` of its ends) has no pose.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np


@dataclass(frozen=True)
class PoseTrack:
    times: np.ndarray  # (N,) s, increasing
    poses: np.ndarray  # (N, 3): x, y (m), yaw (rad)

    @staticmethod
    def from_samples(times, poses) -> "PoseTrack":
        t = np.asarray(times, dtype=float)
        p = np.asarray(poses, dtype=float).reshape(-1, 3)
        order = np.argsort(t, kind="stable")
        t, p = t[order], p[order].copy()
        p[:, 2] = np.unwrap(p[:, 2])
        return PoseTrack(t, p)

    def at(self, t: float, max_gap: float = 0.2) -> Optional[Tuple[float, float, float]]:
        """The pose at time ``t`` (s), or None outside the track."""
        if self.times.size == 0 or t < self.times[0] - max_gap or t > self.times[-1] + max_gap:
            return None
        x = float(np.interp(t, self.times, self.poses[:, 0]))
        y = float(np.interp(t, self.times, self.poses[:, 1]))
        yaw = float(np.interp(t, self.times, self.poses[:, 2]))
        return x, y, float(np.arctan2(np.sin(yaw), np.cos(yaw)))
