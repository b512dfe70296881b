"""Clocks of motion: how long the robot has gone without driving, and whether the mission still gets anywhere.

:class:`CycleMotion` says how the robot moved between two cycles (driving forward, turning on the spot).

One :class:`MotionClock` per question: since when has the robot not driven ``min_motion`` m (path length)?
The explore behaviour keeps two (a goal stalls: restarted at each send; a robot wedged: not restarted by a
send, stopped by a pause), the mission one more in :class:`ProgressWatch` (with finds). Times in sim s.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Optional

from minitask5.common.geometry import Pose, wrap_angle


@dataclass
class MotionClock:
    """The time (s) the robot last drove ``min_motion`` m, and its path length (m) then."""

    min_motion: float = 0.1  # m
    at: float = -math.inf  # s; -inf: not started (the next :meth:`note` starts it)
    length: float = 0.0  # m

    def note(self, now: float, path_length: float) -> bool:
        """Feed the path length (m) driven so far at ``now``: the clock restarts once it grew ``min_motion`` (or
        when it was not started); returns whether it restarted."""
        if path_length - self.length >= self.min_motion or not math.isfinite(self.at):
            self.restart(now, path_length)
            return True
        return False

    def restart(self, now: float, path_length: float) -> None:
        self.at, self.length = now, path_length

    def still_for(self, now: float) -> float:
        """Seconds since the robot last drove ``min_motion`` (inf before the clock started)."""
        return now - self.at

    def hold(self) -> None:
        """Stop the clock (a pause is not standing still): it starts again at the next :meth:`note`."""
        self.at = -math.inf


@dataclass
class ProgressWatch:
    """Stuck when, for ``timeout`` s (sim time), the robot drove less than ``min_motion`` m and found nothing.

    ``timeout`` 0 never declares the mission stuck. :meth:`hold` restarts the clock (while paused).
    """

    timeout: float
    min_motion: float = 0.1  # m
    _clock: MotionClock = field(init=False)
    _finds: int = 0

    def __post_init__(self) -> None:
        self._clock = MotionClock(self.min_motion)

    def stuck(self, now: float, path_length: float, finds: int) -> bool:
        """Feed the latest state (s, m driven so far, objects found so far); True once stuck."""
        if finds != self._finds:
            self._clock.restart(now, path_length)
            self._finds = finds
            return False
        if self._clock.note(now, path_length):
            return False
        return self.timeout > 0.0 and self._clock.still_for(now) >= self.timeout

    def hold(self) -> None:
        self._clock.hold()


@dataclass
class CycleMotion:
    """How the robot moved between the poses (map frame) of the two latest cycles given to :meth:`note`."""

    last: Optional[Pose] = None
    forward: float = 0.0  # m along the heading since the previous cycle (inf: a first pose, no motion known yet)
    turned: float = 0.0  # rad turned since the previous cycle, left positive

    def note(self, pose: Optional[Pose]) -> None:
        """Take this cycle's pose (None: none known: neither driving nor turning)."""
        last, self.last = self.last, pose
        if pose is None or last is None:
            self.forward, self.turned = (0.0 if pose is None else math.inf), 0.0
            return
        self.forward = math.cos(pose[2]) * (pose[0] - last[0]) + math.sin(pose[2]) * (pose[1] - last[1])
        self.turned = wrap_angle(pose[2] - last[2])

    def turning_on_the_spot(self, min_turn: float, max_forward: float) -> bool:
        """Whether it turned at least ``min_turn`` rad while moving at most ``max_forward`` m either way."""
        return abs(self.turned) >= min_turn and abs(self.forward) <= max_forward
