"""A node's decision cycle that survives its own bugs: an exception ends that cycle, not the node.

rospy runs a Timer's callback on a thread of its own; an exception there ends the thread, and
the node, still listed by the master, never decides, beats or logs again. :class:`CycleGuard`
runs each cycle, and when it raises: counts it, logs it with its traceback (at most every
``log_period`` s of wall time, saying what the cycle was working on when it is known), calls the
node's ``on_error`` (hold the robot still, cancel the goal), and lets the next cycle run. No ROS
imports: the node hands it its logger, as executive_smach's core is handed its own.
"""
from __future__ import annotations

import time
import traceback
from typing import Any, Callable, Dict, Optional

Log = Callable[[str], None]


class CycleGuard:
    def __init__(self, node: str, log: Log, on_error: Callable[[], None] = lambda: None, log_period: float = 5.0,
                 clock: Callable[[], float] = time.monotonic, ending: Callable[[], bool] = lambda: False):
        self.node = node
        self.ending = ending  # True while the node shuts down: its topics close under a running cycle
        self.log = log
        self.on_error = on_error
        self.log_period = log_period
        self.clock = clock
        self.count = 0  # cycles that raised
        self.last: Optional[str] = None  # the latest one: "ValueError: ... (while using the scan on /scan)"
        self.working_on = ""  # what the cycle is doing now, set by the node as it goes ("the image on /camera")
        self._logged_at = -float("inf")
        self._unlogged = 0

    def run(self, cycle: Callable[..., Any], *args: Any) -> bool:
        """Run one cycle; False when it raised (then it was logged and ``on_error`` ran)."""
        self.working_on = ""
        try:
            cycle(*args)
            return True
        except Exception as err:  # noqa: BLE001 - whatever a cycle raises must not end the node's decisions
            if self.ending():
                return False  # a publish onto a topic shutdown has closed: no failure of the node's, nobody to hold
            self._record(err, traceback.format_exc())
        try:
            self.on_error()
        except Exception as err:  # noqa: BLE001 - nor may the reaction to it
            self.log(f"{self.node}: could not hold the robot after a failed cycle: {type(err).__name__}: {err}")
        return False

    def _record(self, err: Exception, trace: str) -> None:
        where = f" (while {self.working_on})" if self.working_on else ""
        self.count += 1
        self.last = f"{type(err).__name__}: {err}{where}"
        now = self.clock()
        if now - self._logged_at < self.log_period:
            self._unlogged += 1
            return
        more = f"; {self._unlogged} more since the last report" if self._unlogged else ""
        self.log(f"{self.node}: a decision cycle failed ({self.count} so far{more}): {self.last}; the robot is held "
                 f"and the next cycle runs as usual\n{trace.rstrip()}")
        self._logged_at, self._unlogged = now, 0

    def summary(self) -> Dict[str, Any]:
        """For reports: how many cycles failed and the latest failure."""
        return {"count": self.count, "last": self.last}


class InjectedErrors:
    """A fault on purpose, for tests: with ``every`` > 0 s, :meth:`check` raises once that much sim time has
    passed since the last time it did (or since the start)."""

    def __init__(self, every: float):
        self.every = every
        self._next = every if every > 0 else float("inf")

    def check(self, now: float) -> None:
        if now >= self._next:
            self._next = now + self.every
            raise RuntimeError(f"injected fault: a decision cycle raises every {self.every:g} s")
