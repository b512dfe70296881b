"""Goals the explorer has stopped choosing: visited for good, failed for a while.

A goal that was reached is not chosen again: what is still unseen there cannot be seen from there.
A goal that failed (aborted by move_base, timed out, stalled, interrupted without getting nearer)
may fail for a passing reason - a band closed by a tile seen from the wrong side, a wedge, a
recovery that ran out of time - so it is kept out only for a back-off that doubles at each
failure (``retry_after`` s, then twice that, ...), and for good after ``retries`` retries. When
nothing else is left, the ones waiting are tried at once; and one whose surroundings have changed on
the map since it failed (cells observed, obstacles, tiles within a metre), seen after the robot went
away from where it failed, is tried at once too, up to twice the retries in all. Positions in the
global frame (m), times in sim seconds.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, List, Optional, Tuple

from minitask5.mapping.blacklist import Blacklist

Signature = Tuple[int, ...]  # what the map holds around a place (counts of cells), to tell when it changed


@dataclass
class FailedGoal:
    x: float  # m
    y: float  # m
    why: str  # what the last failure was
    failures: int = 1
    retry_at: float = math.inf  # s: chosen again from then on (inf: given up for good)
    signature: Signature = ()  # the map around it when it last failed
    failed_from: Optional[Tuple[float, float]] = None  # m: where the robot was when it last failed


@dataclass(frozen=True)
class RetryConfig:
    tolerance: float = 0.4  # m: a goal this near a given-up one is the same goal
    retries: int = 2  # times a failed goal is tried again before it is given up for good
    retry_after: float = 60.0  # s kept out after its first failure, doubled at each further one
    map_change: int = 40  # cells: a change this large around a failed goal brings it back at once
    news_distance: float = 1.0  # m the robot must have gone from where the goal failed for a change to be news


class GivenUp:
    """The visited and the failed goals, and which of them are kept out now."""

    def __init__(self, config: RetryConfig = RetryConfig()):
        self.config = config
        self.visited: List[Tuple[float, float]] = []
        self.failed: List[FailedGoal] = []

    def visit(self, x: float, y: float) -> None:
        self.visited.append((x, y))

    def fail(self, x: float, y: float, why: str, now: float, signature: Signature = (),
             robot: Optional[Tuple[float, float]] = None, for_good: bool = False) -> FailedGoal:
        """Record a failure of the goal at (x, y) with the map around it then (``signature``) and the robot at
        ``robot``; returns its entry (``retry_at`` says when it comes back; never, ``for_good``)."""
        entry = self._entry(x, y)
        if entry is None:
            entry = FailedGoal(x, y, why)
            self.failed.append(entry)
        else:
            entry.failures, entry.why = entry.failures + 1, why
        entry.signature, entry.failed_from = signature, robot
        cfg = self.config
        entry.retry_at = (now + cfg.retry_after * 2.0 ** (entry.failures - 1)
                          if entry.failures <= cfg.retries and not for_good else math.inf)
        return entry

    def kept_out(self, now: float) -> Blacklist:
        """Goals not to choose now: every visited one and each failed one still in its back-off."""
        return self.visited_goals().plus(*((f.x, f.y) for f in self.failed if now < f.retry_at))

    def all_goals(self) -> Blacklist:
        """Every goal visited or failed, in back-off or not."""
        return self.visited_goals().plus(*((f.x, f.y) for f in self.failed))

    def visited_goals(self) -> Blacklist:
        """The goals visited (the failed ones left out)."""
        return Blacklist(tuple(self.visited), self.config.tolerance)

    def waiting(self, now: float) -> List[FailedGoal]:
        """Failed goals that will be tried again, later."""
        return [f for f in self.failed if now < f.retry_at < math.inf]

    def retry_now(self, now: float) -> bool:
        """End the back-off of every waiting goal (nothing else is left); False when none was waiting."""
        waiting = self.waiting(now)
        for entry in waiting:
            entry.retry_at = now
        return bool(waiting)

    def revive_changed(self, now: float, signature_of: Callable[[float, float], Signature],
                       robot: Optional[Tuple[float, float]] = None) -> List[FailedGoal]:
        """Bring back at once each kept-out failed goal whose surroundings changed by ``map_change`` cells
        or more since it failed (at most ``2 * (retries + 1)`` failures in all); returns them. A change seen
        while the robot (at ``robot``) is still within ``news_distance`` of where the goal failed is no news:
        a robot wedged beside its goal, turning on the spot, keeps changing the map round it."""
        revived = []
        for entry in self.failed:
            if now >= entry.retry_at or entry.failures >= 2 * (self.config.retries + 1) or not entry.signature:
                continue
            if robot is not None and entry.failed_from is not None and math.hypot(
                    robot[0] - entry.failed_from[0], robot[1] - entry.failed_from[1]) < self.config.news_distance:
                continue
            now_there = signature_of(entry.x, entry.y)
            if sum(abs(a - b) for a, b in zip(now_there, entry.signature)) >= self.config.map_change:
                entry.retry_at, entry.signature = now, now_there
                revived.append(entry)
        return revived

    def for_good(self) -> List[FailedGoal]:
        return [f for f in self.failed if math.isinf(f.retry_at)]

    def reason_at(self, x: float, y: float) -> Optional[str]:
        """Why the goal near (x, y) was given up for good, or None."""
        entry = self._entry(x, y)
        return entry.why if entry is not None and math.isinf(entry.retry_at) else None

    def _entry(self, x: float, y: float) -> Optional[FailedGoal]:
        tolerance = self.config.tolerance
        return next((f for f in self.failed if math.hypot(f.x - x, f.y - y) <= tolerance), None)


@dataclass(frozen=True)
class Unreached:
    """A region left unexplored at the end: a target given up for good (global frame, m and m^2)."""

    x: float
    y: float
    area_m2: float  # what it would have revealed
    kind: str  # "frontier" (unknown floor), "unseen" or "sliver" (floor the camera has not seen)
    why: str
