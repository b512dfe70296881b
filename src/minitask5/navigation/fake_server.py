"""What the scripted fake move_base answers to each goal: a pure schedule, for tests without motion.

``script`` lists outcomes that are used in turn, one per goal, then again from the start:
``succeeded``, ``aborted`` or ``hang`` (never finishes by itself; only a cancel or a new goal
ends it). Each outcome comes ``delay`` seconds after the goal arrived.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Sequence, Tuple

from minitask5.common.params import ParamSpec

OUTCOMES = ("succeeded", "aborted", "hang")

FAKE_PARAMS: Tuple[ParamSpec, ...] = (
    ParamSpec("script", list, ["succeeded"], "-", "Outcomes used in turn, one per goal: succeeded, aborted, hang."),
    ParamSpec("delay", float, 1.0, "s", "Time from a goal to its outcome (large = a slow move_base).", 0.0),
    ParamSpec("startup_delay", float, 0.0, "s", "The action server starts this late (absent at start).", 0.0),
    ParamSpec("rate", float, 10.0, "Hz", "Cycles per second (feedback, outcomes).", 1.0, 100.0),
)


@dataclass(frozen=True)
class FakeSchedule:
    """Outcome and timing of each goal."""

    script: Tuple[str, ...]
    delay: float

    @staticmethod
    def from_params(script: Sequence[str], delay: float) -> "FakeSchedule":
        if not script:
            raise ValueError("parameter ~script: must list at least one outcome")
        bad = [s for s in script if s not in OUTCOMES]
        if bad:
            raise ValueError(f"parameter ~script: unknown outcome {bad[0]!r} (use {', '.join(OUTCOMES)})")
        return FakeSchedule(tuple(script), float(delay))

    def outcome(self, goal_number: int) -> str:
        """The outcome of the ``goal_number``-th goal (0-based)."""
        return self.script[goal_number % len(self.script)]

    def result_due(self, goal_number: int, received: float, now: float) -> Optional[str]:
        """The outcome to report now (s), or None while the goal should stay active."""
        outcome = self.outcome(goal_number)
        if outcome == "hang" or now - received < self.delay:
            return None
        return outcome
