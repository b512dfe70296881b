"""What a navigator control cycle gives back: the goal's status and the command (navigation/navigator.py)."""
from __future__ import annotations

from dataclasses import dataclass
from enum import Enum


class Status(Enum):
    IDLE = "idle"
    ACTIVE = "active"
    SUCCEEDED = "succeeded"
    ABORTED = "aborted"


@dataclass
class Output:
    """A control cycle's result: command (m/s, rad/s), status, a message when it ends or changes."""

    v: float
    w: float
    status: Status
    message: str = ""
    new_plan: bool = False
    limited: bool = False
