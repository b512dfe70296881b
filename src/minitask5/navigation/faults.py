"""Seeded navigator faults, for testing the explorer against a move_base that misbehaves.

- aborts a share of the goals it accepted, or the first few far ones, a while after accepting them (a far goal
  replaced before its abort was due does not use up one of the first few: the fault strikes however soon the
  explorer changes its mind);
- is absent at the start: the action server comes up only after a delay;
- dies mid-mission (once: a respawned navigator does not die again).

Times are sim seconds; every draw comes from the generator handed in.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np


@dataclass(frozen=True)
class NavFaultConfig:
    """Share of goals aborted (0..1), and delays (s; 0 = no such fault)."""

    abort_share: float = 0.0
    abort_first: int = 0  # this many goals at least abort_min_distance away are aborted too, the first ones that last
    abort_min_distance: float = 0.0  # m from the robot when accepted
    abort_after: float = 2.0  # s after the goal was accepted
    start_delay: float = 0.0  # s of sim time before the action server starts
    exit_after: float = 0.0  # s of sim time after which the node exits with an error, once


class NavFaults:
    """Decides, goal by goal and cycle by cycle, which faults strike."""

    def __init__(self, config: NavFaultConfig, rng: np.random.Generator, exited_before: bool = False):
        self.config = config
        self.rng = rng
        self.exited_before = exited_before
        self.abort_at: Optional[float] = None
        self.aborted = 0
        self.first_aborted = 0  # aborts done for abort_first
        self.doomed_first = False  # whether the running goal's abort counts for abort_first

    def server_may_start(self, now: float) -> bool:
        return now >= self.config.start_delay

    def goal_accepted(self, now: float, distance: float = math.inf) -> None:
        """Draw whether the goal accepted at ``now``, ``distance`` m from the robot, will be aborted, and when."""
        cfg = self.config
        doomed = cfg.abort_share > 0 and self.rng.random() < cfg.abort_share
        self.doomed_first = distance >= cfg.abort_min_distance and self.first_aborted < cfg.abort_first
        self.abort_at = now + self.config.abort_after if doomed or self.doomed_first else None

    def goal_ended(self) -> None:
        self.abort_at = None
        self.doomed_first = False

    def abort_due(self, now: float) -> bool:
        """Whether the running goal must be aborted now (once per doomed goal)."""
        if self.abort_at is None or now < self.abort_at:
            return False
        self.abort_at = None
        self.aborted += 1
        self.first_aborted += self.doomed_first
        self.doomed_first = False
        return True

    def exit_due(self, now: float) -> bool:
        """Whether the node must die now: after ``exit_after``, and only if it has not died before."""
        return self.config.exit_after > 0 and not self.exited_before and now >= self.config.exit_after
