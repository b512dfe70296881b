"""A logger for the ROS-free cores: three emit functions and a clock, throttled per call site.

rospy's ``log*_throttle`` keys its throttle on the line that calls it; behind an adapter every
message would share that one line, and one warning would silence all others. Here the key is the
line that calls :meth:`ThrottledLog.warn` (or ``info``, ``error``).
"""
from __future__ import annotations

import sys
from typing import Callable, Dict, Tuple

Emit = Callable[[str], None]


class ThrottledLog:
    """``every`` > 0 lets a call site through at most once per ``every`` seconds of ``clock``."""

    def __init__(self, info: Emit, warn: Emit, error: Emit, clock: Callable[[], float]):
        self._emit = {"info": info, "warn": warn, "error": error}
        self._clock = clock
        self._last: Dict[Tuple[str, int], float] = {}

    def info(self, text: str, every: float = 0.0) -> None:
        self._say("info", text, every)

    def warn(self, text: str, every: float = 0.0) -> None:
        self._say("warn", text, every)

    def error(self, text: str, every: float = 0.0) -> None:
        self._say("error", text, every)

    def _say(self, level: str, text: str, every: float) -> None:
        if every > 0.0:
            caller = sys._getframe(2)
            key = (caller.f_code.co_filename, caller.f_lineno)
            now = self._clock()
            last = self._last.get(key)
            if last is not None and 0.0 <= now - last < every:  # a clock that ran back lets it through
                return
            self._last[key] = now
        self._emit[level](text)
