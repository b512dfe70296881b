"""Wall time of one in-process mission (issue 18) and where it goes: the simulator's physics, laser and camera,
the explorer's cycles and the navigator's, timed per part as the engine steps them.

Issue 18's target is a whole training-world mission in under 10 s of wall time on one core; the figure printed
against it scales this run's wall time to WHOLE_MISSION_S of sim time.
"""
from __future__ import annotations

import tempfile
import time
from pathlib import Path
from typing import Dict

import minitask5.evaluation.preload  # noqa: F401 - the forkserver's warm-up: no part's time compiles a kernel
from minitask5.evaluation.inprocess import run_inprocess
from minitask5.world import open_world

TARGET_WALL_S = 10.0  # issue 18: a training-world mission in under this on one core
WHOLE_MISSION_S = 231.0  # s of sim time: the default policy's mean whole mission in the 33-world table (session 24)


def bench_mission(world_name: str, seconds: float, seed: int) -> Dict[str, float]:
    """Run the mission for ``seconds`` of sim time (or until it ends); print and return the figures."""
    world = open_world(world_name)
    with tempfile.TemporaryDirectory() as folder:
        started = time.perf_counter()
        mission = run_inprocess(world, Path(folder), None, seed, seconds)
        wall = time.perf_counter() - started
    sim_s = mission.clock
    print(f"# in-process mission: {world.name}, seed {seed}, {sim_s:.0f} s of sim time "
          f"(finished: {mission.mission.finished})")
    print(f"wall {wall:.1f} s, {sim_s / wall:.1f}x real time; per part (s, share of the wall time):")
    parts = dict(sorted(mission.spent.items(), key=lambda item: -item[1]))
    for name, spent in parts.items():
        print(f"  {name:10s} {spent:6.2f}  {spent / wall:5.1%}")
    print(f"  {'the rest':10s} {wall - sum(parts.values()):6.2f}  (start, reports, the loop)")
    whole = wall * WHOLE_MISSION_S / max(sim_s, 1e-9)
    print(f"a whole mission ({WHOLE_MISSION_S:.0f} s of sim time) at this pace: {whole:.1f} s, "
          f"{whole / TARGET_WALL_S:.2f}x the target of {TARGET_WALL_S:.0f} s")
    return {"wall_s": wall, "sim_s": sim_s, **{f"{name}_s": spent for name, spent in parts.items()}}
