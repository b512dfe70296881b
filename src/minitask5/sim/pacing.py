"""Pacing of sim time against wall time and against the nodes it serves.

With a real-time factor ``speed`` > 0, sim time t is due at wall time start + t / speed.
With ``speed`` 0 the simulator runs as fast as it can, but never more than ``lag`` seconds
of sim time ahead of the last heartbeat of any synced node (a node reports the sim time of
each decision cycle once the cycle's commands are out). A node's next cycle is only due once
sim time has reached it, so the bound is raised to a node's cycle period (the median spacing
of its recent beats) plus ``PERIOD_MARGIN``: a node slower than ``lag`` allows is not waited
for forever. With ``lag`` a little over the nodes' period (the default 0.12 s for 10 Hz nodes)
the nodes run in lockstep with sim time: each cycle sees the world of its own time and its
command acts within a physics step or two, as the nodes of a real robot keeping up with real
time do; a larger ``lag`` lets the physics run on while the nodes think (faster in wall time,
but each command acts up to ``lag`` late). A node expected but not heard yet counts as having
reported sim time 0, so sim time waits for it from the start, for up to ``startup_timeout``
wall seconds (nodes take a few seconds to start). A heartbeat silent for ``timeout`` wall
seconds is no longer waited for until it speaks again, so a dead node cannot freeze the
simulation.

Before its first step a synced simulator also waits (:class:`StartupGate`) until every node that has
subscribed to its topics is connected to them: at full speed, the second a late subscriber's connection
takes would be many seconds of sim time its node misses (a start 10 s late, seen under load).
"""
from __future__ import annotations

import statistics
from collections import deque
from dataclasses import dataclass, field
from typing import Deque, Dict, List, Mapping, Optional, Tuple

PERIOD_MARGIN = 0.02  # s of sim time past a node's next cycle that the bound allows (two physics steps)
SPACINGS_KEPT = 5  # beats' spacings the period is the median of
SPACINGS_NEEDED = 3  # fewer say nothing yet (one long gap is a stall, not a period)


@dataclass
class Heartbeat:
    """Latest sim time (s) a node reported and the wall time (s) it arrived."""

    sim_time: float
    wall_time: float
    heard: bool = True
    spacings: Deque[float] = field(default_factory=lambda: deque(maxlen=SPACINGS_KEPT))  # s between beats

    def period(self) -> float:
        """The node's cycle period (s of sim time) as its recent beats show it (0 until SPACINGS_NEEDED)."""
        return statistics.median(self.spacings) if len(self.spacings) >= SPACINGS_NEEDED else 0.0


@dataclass
class Pacer:
    """Decides how long the simulator should wait before stepping to a sim time."""

    speed: float
    lag: float = 0.12
    timeout: float = 2.0
    startup_timeout: float = 30.0
    heartbeats: Dict[str, Heartbeat] = field(default_factory=dict)
    wall_start: Optional[float] = None
    sim_start: float = 0.0

    def expect(self, name: str, sim_time: float, wall_time: float) -> None:
        """Wait for node ``name`` from ``sim_time`` on, although it has not reported yet."""
        self.heartbeats[name] = Heartbeat(sim_time, wall_time, heard=False)

    def beat(self, name: str, sim_time: float, wall_time: float) -> None:
        """Record that node ``name`` finished its cycle for ``sim_time``."""
        beat = self.heartbeats.get(name)
        if beat is None:
            self.heartbeats[name] = Heartbeat(sim_time, wall_time)
            return
        if beat.heard and sim_time > beat.sim_time:
            beat.spacings.append(sim_time - beat.sim_time)
        beat.sim_time, beat.wall_time, beat.heard = sim_time, wall_time, True

    def realtime_wait(self, sim_time: float, wall_now: float) -> float:
        """Wall seconds to sleep before ``sim_time`` is due at the real-time factor (0 if due)."""
        if self.speed <= 0:
            return 0.0
        if self.wall_start is None:
            self.wall_start, self.sim_start = wall_now, sim_time
        due = self.wall_start + (sim_time - self.sim_start) / self.speed
        return max(0.0, due - wall_now)

    def blocking(self, sim_time: float, wall_now: float) -> List[str]:
        """Synced nodes that ``sim_time`` would outrun by more than ``lag``, or than their own period and
        ``PERIOD_MARGIN`` where that is more (empty: free to step)."""
        return [name for name, beat in sorted(self.heartbeats.items())
                if sim_time > beat.sim_time + max(self.lag, beat.period() + PERIOD_MARGIN)
                and wall_now - beat.wall_time < (self.timeout if beat.heard else self.startup_timeout)]

    def all_heard(self) -> bool:
        """Whether every synced node has reported at least once."""
        return all(beat.heard for beat in self.heartbeats.values())


@dataclass
class StartupGate:
    """Holds sim time at its start until the synced nodes are heard and every subscriber of the simulator's
    topics is connected, or for ``timeout`` wall seconds at most."""

    timeout: float
    wall_start: Optional[float] = None
    open: bool = False
    timed_out: bool = False
    waiting_for: List[str] = field(default_factory=list)  # topics with a registered subscriber not connected

    def holds(self, all_heard: bool, subscribers: Mapping[str, Tuple[int, int]], wall_now: float) -> bool:
        """Whether to hold sim time still; ``subscribers``: per topic, (subscribers the master lists other than
        the simulator, connections the simulator's publisher has). Once open it stays open."""
        if self.open:
            return False
        if self.wall_start is None:
            self.wall_start = wall_now
        self.waiting_for = [topic for topic, (registered, connected) in sorted(subscribers.items())
                            if connected < registered]
        if all_heard and not self.waiting_for:
            self.open = True
        elif wall_now - self.wall_start >= self.timeout:
            self.open = self.timed_out = True
        return not self.open
