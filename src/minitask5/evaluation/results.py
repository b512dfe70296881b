"""One mission's result: the explorer's report and the simulator's statistics scored against the world.

Inputs are what a mission leaves on disk (report.json, report_map.yaml, stats.json); nothing
here runs ROS. Distances in m, times in sim seconds unless named ``wall``.
"""
from __future__ import annotations

import functools
import json
import math
from pathlib import Path
from typing import Any, Dict, Optional, Tuple

import cv2
import numpy as np

from minitask5.evaluation.scoring import score_objects
from minitask5.common.gridgeom import GridGeometry, resample_nearest
from minitask5.maps import FREE, OCCUPIED, UNKNOWN, GridMap, MapFileError, load_map, rasterize_tiles, rasterize_world
from minitask5.robot import WAFFLE
from minitask5.sim.coverage import coverage_from_dict
from minitask5.world import World

MATCH_RADIUS = 0.5  # m: a report farther than this from every true object of its class is false
PREMATURE_M2 = 1.0  # m^2: a mission that ends by itself with more reachable floor unseen than this ended too soon
SELF_ENDS = ("explored", "unreachable", "stuck")  # how a mission ends by itself (not at its time limit)


@functools.lru_cache(maxsize=16)
def reachable_floor(world: World, resolution: float = 0.05) -> GridMap:
    """The floor the robot can cover, as a map (0 = reachable): every cell its footprint can reach from
    the spawn, its centre kept half the body's width from solids and tiles (it may not drive onto a
    tile, but the laser sees across one). Kept per world (a mission's result asks three times, and the
    evaluator scores every seed of a world): its data is read-only."""
    truth = rasterize_world(world, resolution)
    tiles = rasterize_tiles(world, resolution).data == OCCUPIED
    half_width = WAFFLE.width / 2.0
    free = truth.data == FREE
    blocked = (truth.data == OCCUPIED) | tiles
    clearance = cv2.distanceTransform((~blocked).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    centres = (free & (clearance * resolution > half_width)).astype(np.uint8)
    _, labels = cv2.connectedComponents(centres, connectivity=8)
    rows, cols = np.nonzero(centres)
    if rows.size == 0:
        unknown = np.full(truth.data.shape, UNKNOWN, dtype=np.int8)
        unknown.setflags(write=False)
        return GridMap(unknown, truth.resolution, truth.origin)
    row, col = truth.cell_of(world.robot_pose.x, world.robot_pose.y)
    nearest = int(np.argmin(np.hypot(rows - row, cols - col)))  # the spawn may hug a wall
    spawn_label = labels[rows[nearest], cols[nearest]]
    side = 2 * int(np.ceil(half_width / resolution)) + 1
    body = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (side, side))
    swept = cv2.dilate((labels == spawn_label).astype(np.uint8), body) > 0
    data = np.full(truth.data.shape, UNKNOWN, dtype=np.int8)
    data[swept & free] = FREE
    data.setflags(write=False)
    return GridMap(data, truth.resolution, truth.origin)


def laser_coverage(world: World, explored: Optional[GridMap]) -> float:
    """Share (0..1) of the floor the robot can reach (:func:`reachable_floor`) that the explored grid
    holds as observed."""
    reachable, observed, _ = _reachable_and_observed(world, explored)
    if not reachable.any():
        return 0.0
    return float((observed & reachable).sum()) / float(reachable.sum())


def unseen_floor_m2(world: World, explored: Optional[GridMap]) -> float:
    """Area (m^2) of the floor the robot can reach that the explored grid never observed."""
    reachable, observed, resolution = _reachable_and_observed(world, explored)
    return float((reachable & ~observed).sum()) * resolution ** 2


def _reachable_and_observed(world: World, explored: Optional[GridMap]):
    """Reachable floor and observed cells (bool grids on the true map's geometry), and its resolution (m)."""
    truth = reachable_floor(world)
    reachable = truth.data == FREE
    if explored is None:
        return reachable, np.zeros_like(reachable), truth.resolution
    source = GridGeometry(explored.resolution, explored.origin[0], explored.origin[1], explored.width,
                          explored.height)
    target = GridGeometry(truth.resolution, truth.origin[0], truth.origin[1], truth.width, truth.height)
    observed = resample_nearest(explored.data, source, target, UNKNOWN) != UNKNOWN
    return reachable, observed, truth.resolution


def laser_unseen_m2(world: World, stats: Dict[str, Any]) -> Optional[float]:
    """Area (m^2) of the floor the robot can reach that no beam of its laser looked at, by the simulator's
    true poses (stats ``laser_seen``, sim/coverage.py); None when the statistics do not hold it (older runs).

    Unlike :func:`unseen_floor_m2` this does not depend on how well the explorer registered its map: a map
    mapped a few cm off along a wall leaves no strip "unseen" here."""
    if not isinstance(stats.get("laser_seen"), dict):
        return None
    source, seen = coverage_from_dict(stats["laser_seen"])
    truth = reachable_floor(world)
    target = GridGeometry(truth.resolution, truth.origin[0], truth.origin[1], truth.width, truth.height)
    observed = resample_nearest(seen.astype(np.int8), source, target, 0) == 1
    return float(((truth.data == FREE) & ~observed).sum()) * truth.resolution ** 2


def camera_unseen_m2(report: Dict[str, Any]) -> Optional[float]:
    """Drivable floor (m^2) the explorer's camera never saw, by its own count (None: not in the report).
    Reports from before ``camera_unseen_m2`` give the uncovered share of all mapped free floor instead."""
    if report.get("camera_unseen_m2") is not None:
        return float(report["camera_unseen_m2"])
    coverage, mapped = report.get("camera_coverage"), report.get("mapped_free_m2")
    if coverage is None or mapped is None:
        return None
    return round((1.0 - float(coverage)) * float(mapped), 2)


def premature(finished: Optional[str], laser_unseen: float, camera_unseen: Optional[float]) -> bool:
    """Whether a mission that ended by itself left over PREMATURE_M2 of reachable floor unseen by the
    laser or by the camera."""
    return finished in SELF_ENDS and (laser_unseen > PREMATURE_M2 or (camera_unseen or 0.0) > PREMATURE_M2)


def mission_result(world: World, policy: str, seed: int, folder: Path, wall_s: float,
                   oracle_s: Optional[float], error: Optional[str] = None,
                   time_limit_s: Optional[float] = None) -> Dict[str, Any]:
    """Score the mission whose files are in ``folder``; a missing or broken file makes it an ``error``.

    ``time_limit_s`` (sim s) is the mission's bound, kept so that summaries can count a mission that
    did not find every object at the limit.
    """
    report, stats, explored, problem = _mission_files(folder, error)
    floor, problem = _floor_fields(world, report, stats, explored, folder, problem)
    finished = "error" if problem else report.get("finished")
    return {
        "world": world.name, "policy": policy, "seed": seed,
        "finished": finished, "error": problem,
        "sim_time_s": report.get("elapsed_s"), "wall_time_s": round(wall_s, 1), "time_limit_s": time_limit_s,
        "path_length_m": report.get("path_length_m"),
        "collisions": stats.get("collisions"), "tile_entries": stats.get("tile_entries"),
        **floor,
        "premature": premature(finished, floor["unseen_laser_m2"], floor["unseen_camera_m2"]),
        "unreached": report.get("unreached", []),
        **_object_fields(world, report),
        "oracle_time_s": None if oracle_s is None else round(oracle_s, 1),
        "errors": {"explorer": (report.get("errors") or {}).get("count", 0),
                   "sim": (stats.get("errors") or {}).get("count", 0),
                   "last": (report.get("errors") or {}).get("last") or (stats.get("errors") or {}).get("last")},
    }


def _mission_files(folder: Path, error: Optional[str]
                   ) -> Tuple[Dict[str, Any], Dict[str, Any], Optional[GridMap], Optional[str]]:
    """The report, the simulator's statistics and the explored map in ``folder``, and the first problem
    (``error``, else a missing or unreadable report or statistics; a missing map is no problem)."""
    report, stats, problem = _read(folder / "report.json"), _read(folder / "stats.json"), error
    if report is None and problem is None:
        problem = f"no readable report in {folder}"
    if stats is None and problem is None:
        problem = f"no readable simulator statistics in {folder}"
    try:
        explored: Optional[GridMap] = load_map(folder / "report_map.yaml")
    except (MapFileError, OSError):
        explored = None
    return report or {}, stats or {}, explored, problem


def _floor_fields(world: World, report: Dict[str, Any], stats: Dict[str, Any], explored: Optional[GridMap],
                  folder: Path, problem: Optional[str]) -> Tuple[Dict[str, Any], Optional[str]]:
    """How much of the reachable floor the laser and the camera covered (result fields), and the problem
    (a malformed ``laser_seen`` becomes one when there is none yet)."""
    map_unseen, camera_unseen = round(unseen_floor_m2(world, explored), 2), camera_unseen_m2(report)
    try:
        looked_unseen = laser_unseen_m2(world, stats)
    except ValueError as err:
        looked_unseen, problem = None, problem or f"{folder / 'stats.json'}: {err}"
    laser_unseen = map_unseen if looked_unseen is None else round(looked_unseen, 2)
    return {"coverage": round(laser_coverage(world, explored), 4), "camera_coverage": report.get("camera_coverage"),
            "unseen_laser_m2": laser_unseen, "unseen_map_m2": map_unseen, "unseen_camera_m2": camera_unseen}, problem


def _object_fields(world: World, report: Dict[str, Any]) -> Dict[str, Any]:
    """The reported objects scored against the world's (result fields)."""
    reported = report.get("objects", [])
    score = score_objects(world, reported, MATCH_RADIUS)
    found_times = [reported[r]["found_at_s"] for r, _, _ in score.matches]
    all_found = score.all_found and bool(found_times)
    return {
        "objects_total": score.objects_total, "objects_found": score.objects_found,
        "false_positives": score.false_positives, "repeats": score.repeats,
        "localisation_errors_m": [round(e, 3) for e in score.localisation_errors],
        "max_localisation_error_m": None if not score.localisation_errors else round(score.max_error, 3),
        "time_to_all_objects_s": max(found_times) if all_found else None,
    }


def time_or_limit(result: Dict[str, Any]) -> Optional[float]:
    """Time to all objects (sim s), or the mission's time limit when not all were found (a lower bound
    of the time it would have needed); None when neither is known."""
    if result.get("time_to_all_objects_s") is not None:
        return result["time_to_all_objects_s"]
    return result.get("time_limit_s")


def succeeded(result: Dict[str, Any]) -> bool:
    """All objects found, no collision, no tile entry, no false report, no error, no premature end."""
    return (result["finished"] != "error" and result["objects_found"] == result["objects_total"]
            and result["collisions"] == 0 and result["tile_entries"] == 0 and result["false_positives"] == 0
            and not result.get("premature", False))


def _read(path: Path) -> Optional[Dict[str, Any]]:
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def finite_or_none(value: Any) -> Optional[float]:
    """``value`` as a float, or None when missing or not finite."""
    if value is None:
        return None
    value = float(value)
    return value if math.isfinite(value) else None


def mean_std(values) -> Dict[str, Optional[float]]:
    """Mean and sample standard deviation of the finite values (None when there are none)."""
    kept = np.array([v for v in (finite_or_none(x) for x in values) if v is not None])
    if kept.size == 0:
        return {"mean": None, "std": None, "n": 0}
    return {"mean": round(float(kept.mean()), 3), "std": round(float(kept.std(ddof=1)) if kept.size > 1 else 0.0, 3),
            "n": int(kept.size)}
