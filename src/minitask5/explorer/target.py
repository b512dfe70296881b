"""What the explorer may drive to next (found by explorer/targets.py): positions in metres in the global frame,
headings in radians."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Tuple


@dataclass(frozen=True)
class Target:
    """Somewhere worth driving to: goal (m) and heading (rad), what it is, its score (lower is better)."""

    x: float
    y: float
    yaw: float
    kind: str  # "frontier" (laser), "unseen" (camera), "sliver" (camera, the end sweep) or "look" (at a closed region)
    score: float
    path_m: float = math.inf  # path length from the robot on the explorer's grid (m)
    gain_m2: float = 0.0  # what a visit may reveal: unknown area near a frontier, unseen area of a camera target
    look_at: Optional[Tuple[float, float]] = None  # m: the middle of the unseen area a camera target's goal views
    one_try: bool = False  # given up for good at its first failure (slivers, looks: not worth a retry)
