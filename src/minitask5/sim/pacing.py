"""Pacing of sim time against wall time and against the nodes it serves.

With a real-time factor ``speed`` > 0, sim time t is due at wall time start + t / speed.
With ``speed`` 0 the simulator runs as fast as it can, but never more than ``lag`` seconds
of sim time ahead of the last heartbeat of any synced node (a node reports the sim time
of each decision cycle it finished). ``lag`` must exceed the longest cycle period of a synced
node: a node's next cycle is only due once sim time has reached it, so a smaller lag would
make the simulator wait for a cycle that cannot come. A node expected but not heard yet counts
as having reported sim time 0, so sim time waits for it from the start, for up to
``startup_timeout`` wall seconds (nodes take a few seconds to start). A heartbeat silent for
``timeout`` wall seconds is no longer waited for until it speaks again, so a dead node cannot
freeze the simulation.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, Optional


@dataclass
class Heartbeat:
    """Latest sim time (s) a node reported and the wall time (s) it arrived."""

    sim_time: float
    wall_time: float
    heard: bool = True


@dataclass
class Pacer:
    """Decides how long the simulator should wait before stepping to a sim time."""

    speed: float
    lag: float = 0.25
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
        self.heartbeats[name] = Heartbeat(sim_time, wall_time)

    def realtime_wait(self, sim_time: float, wall_now: float) -> float:
        """Wall seconds to sleep before ``sim_time`` is due at the real-time factor (0 if due)."""
        if self.speed <= 0:
            return 0.0
        if self.wall_start is None:
            self.wall_start, self.sim_start = wall_now, sim_time
        due = self.wall_start + (sim_time - self.sim_start) / self.speed
        return max(0.0, due - wall_now)

    def blocking(self, sim_time: float, wall_now: float) -> List[str]:
        """Synced nodes that ``sim_time`` would outrun by more than ``lag`` (empty: free to step)."""
        return [name for name, beat in sorted(self.heartbeats.items())
                if sim_time > beat.sim_time + self.lag
                and wall_now - beat.wall_time < (self.timeout if beat.heard else self.startup_timeout)]
