"""Whether the mission is still getting anywhere: the robot moves or finds something now and then."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional


@dataclass
class ProgressWatch:
    """Stuck when, for ``timeout`` s (sim time), the robot drove less than ``min_motion`` m and found nothing.

    ``timeout`` 0 never declares the mission stuck. :meth:`hold` restarts the clock (while paused).
    """

    timeout: float
    min_motion: float = 0.1  # m
    _since: Optional[float] = None
    _path_length: float = 0.0
    _finds: int = 0

    def stuck(self, now: float, path_length: float, finds: int) -> bool:
        """Feed the latest state (s, m driven so far, objects found so far); True once stuck."""
        if (self._since is None or path_length - self._path_length >= self.min_motion or finds != self._finds):
            self._since, self._path_length, self._finds = now, path_length, finds
            return False
        return self.timeout > 0.0 and now - self._since >= self.timeout

    def hold(self) -> None:
        self._since = None
