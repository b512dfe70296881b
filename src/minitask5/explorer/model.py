"""What the explorer knows: its grid, the camera coverage, the tiles, the objects, its path.

Fed by the ROS layer with classified scans and camera images (poses in the global frame);
asked by the behaviours for what is ahead of the robot and where to go next. Positions in
metres in the global frame (``map``), angles in radians, times in sim seconds.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, List, Optional, Sequence, Tuple

import numpy as np

from minitask5.common.geometry import Pose
from minitask5.mapping.blacklist import Blacklist
from minitask5.mapping.coverage import CoverageConfig, CoverageLayer, FloorCheck
from minitask5.mapping.frontiers import FrontierConfig
from minitask5.mapping.occupancy import GridConfig, OccupancyGrid
from minitask5.maps import GridMap
from minitask5.perception.blobs import (DEFAULT_CLASSES, Blob, BlobConfig, class_mask, detect_blobs,
                                        every_nth_pixel, to_hsv)
from minitask5.perception.camera_model import CameraPose, Intrinsics, nearest_floor
from minitask5.perception.localise import LocaliseConfig, Sighting, localise, seen_apart
from minitask5.perception.objects import MemoryConfig, ObjectMemory, TrackedObject
from minitask5.perception.tiles import KeepoutLayer, TileConfig, ranges_by_bearing, sampled_tile_points, wall_margin
from minitask5.driven import TILE_CLEARANCE, driven_mask
from minitask5.explorer.reach import Reachability
from minitask5.explorer.safety import MotionSafety
from minitask5.explorer.targets import Target, TargetSearch
from minitask5.robot import INSCRIBED_RADIUS, WAFFLE
from minitask5.scan import ScanPoints, transform_points

BODY_CELLS = 2  # cells round the centre's path that the body has surely covered (0.1 m at 0.05 m a cell)


@dataclass(frozen=True)
class ModelConfig:
    grid: GridConfig = field(default_factory=GridConfig)
    coverage: CoverageConfig = field(default_factory=CoverageConfig)
    frontiers: FrontierConfig = field(default_factory=FrontierConfig)
    blobs: BlobConfig = field(default_factory=BlobConfig)
    localise: LocaliseConfig = field(default_factory=LocaliseConfig)
    memory: MemoryConfig = field(default_factory=MemoryConfig)
    tiles: TileConfig = field(default_factory=TileConfig)
    min_unseen_area: float = 0.3  # m^2
    sweep_min_area: float = 0.1  # m^2: when nothing larger is left, unseen areas this large that a view takes in
    sweep_until: float = 0.8  # m^2: are looked at while more than this much reachable floor is unseen
    sweep_reach: float = 3.0  # m: views within this path length of the robot first, else the nearest
    unseen_chunk: float = 2.0  # m: unseen areas larger than this squared are cut into squares of this side
    unseen_join: float = 1.0  # m: unseen pieces nearer each other than this are one area
    robot_radius: float = INSCRIBED_RADIUS  # m: as the planner's, so that what the explorer calls reachable is
    keepout_radius: float = 0.27  # m: goals keep this far off tiles, so the body can turn there
    tile_clearance: float = TILE_CLEARANCE  # m: paths keep this far off tiles, as the planner's hard limit
    turn_clearance: float = 0.28  # m: goals keep this far from obstacles where they can, so the body can turn there
    goal_xy_tolerance: float = 0.0  # m: move_base may stop this far short of a goal (frontier headings; 0: off)
    detection_range: float = 3.5  # m
    found_margin: float = 0.4  # m beyond the association radius within which a blob is a known object
    apart_radius: float = 0.4  # m: two blobs of one class in one image, a gap behind them, this far apart: two objects
    known_object_rule: str = "distance"  # or "cardinal": the original design's same-direction rule
    reachable_targets_only: bool = True  # False: frontiers need no way on this grid (the planner finds one or fails)
    map_update_period: float = 0.0  # s between grid updates (0: every scan given)


@dataclass
class ObjectInView:
    """A red or green blob in the latest image: bearing from the camera (rad), range (m), map position."""

    cls: str
    bearing: float
    range: float
    x: float
    y: float
    known: bool


class WorldModel:
    def __init__(self, config: ModelConfig = ModelConfig(), on_found=lambda obj: None):
        self.config = config
        self.grid = OccupancyGrid(config.grid)
        self.coverage = CoverageLayer(self.grid.geometry, config.coverage)
        self.keepout = KeepoutLayer(self.grid.geometry, config.tiles)
        self.memory = ObjectMemory(config.memory, on_found=on_found)
        self.path: List[Tuple[float, float]] = []
        self.path_length = 0.0
        self.laser_points = np.zeros((0, 2))  # latest hits in the global frame
        self.laser_origin: Optional[Pose] = None
        self.objects_in_view: List[ObjectInView] = []
        self.blue_points = np.zeros((0, 2))  # latest blue floor points in the global frame
        self.safety = MotionSafety(self)
        self.last_targets: List[Target] = []  # the targets found by the latest call to targets()
        self._tile_cells = np.zeros((0, 2))
        self._tile_cells_version = -1
        self._frame = 0  # images taken so far: two blobs of one class in one image are two objects
        self._grid_stamp: Optional[float] = None  # s: when the grid last took a scan
        self.near_floor = 0.0  # m ahead of the camera to the nearest floor its images show (latest image)
        self.reach = Reachability(self)  # where the body can go: explorer/reach.py
        self.search = TargetSearch(self)  # where to go next: explorer/targets.py

    # ----------------------------------------------------------------- inputs

    def add_pose(self, pose: Pose) -> None:
        if self.path:
            step = math.hypot(pose[0] - self.path[-1][0], pose[1] - self.path[-1][1])
            if step < 0.02:
                return
            self.path_length += step
        self.path.append((pose[0], pose[1]))

    def seed_map(self, prebuilt: GridMap) -> None:
        """Start from a prebuilt map (nav_msgs values, in the global frame): its walls and free space are
        taken as known, so exploring is left to what the camera has not seen."""
        self.grid.seed(prebuilt)
        self.coverage.regrid(self.grid.geometry)
        self.keepout.regrid(self.grid.geometry)

    @property
    def grid_stamp(self) -> float:
        """Stamp (s) of the latest scan the grid took; -inf before the first."""
        return -math.inf if self._grid_stamp is None else self._grid_stamp

    def grid_due(self, stamp: float) -> bool:
        """Whether the grid takes a scan stamped ``stamp`` (s): ``map_update_period`` has passed (or time ran back)."""
        last = self._grid_stamp
        return last is None or not 0.0 <= stamp - last < self.config.map_update_period

    def add_scan(self, laser_pose: Pose, scan: ScanPoints, stamp: float = 0.0,
                 grid_scan: Optional[ScanPoints] = None) -> None:
        """Take a scan from ``laser_pose`` at ``stamp`` (s): all of it as the latest laser points, and
        ``grid_scan`` (default: the same scan) into the grid unless the grid was updated less than
        ``map_update_period`` ago."""
        if self.grid_due(stamp):
            self._grid_stamp = stamp
            self.grid.update(laser_pose, scan if grid_scan is None else grid_scan)
            self.coverage.regrid(self.grid.geometry)
            self.keepout.regrid(self.grid.geometry)
        self.laser_points = transform_points(scan.hits, *laser_pose)
        self.laser_origin = laser_pose

    def add_image(self, image: np.ndarray, intrinsics: Intrinsics, camera: CameraPose, now: float,
                  encoding: str = "rgb8") -> None:
        """Detect objects and tiles in an rgb8/bgr8 image taken from ``camera``; update coverage."""
        cfg = self.config
        in_view: List[ObjectInView] = []
        coarse = to_hsv(every_nth_pixel(image, 2), encoding)
        ranges = ranges_by_bearing(self.laser_points, camera)
        self._frame += 1
        blobs = detect_blobs(image, cfg.blobs, encoding, classes=("red", "green"), coarse_hsv=coarse)
        for sighting, apart_from in self._sightings(blobs, intrinsics, camera, ranges):
            known = self._is_found(sighting, camera, apart_from)
            if not known or self.config.known_object_rule == "distance":
                # later, nearer sightings of a found object refine where it is
                self.memory.add(sighting, now, self._frame, apart_from)
            in_view.append(ObjectInView(sighting.cls, sighting.bearing, sighting.range, sighting.x, sighting.y,
                                        known or self._is_found(sighting, camera, apart_from)))
        self.objects_in_view = in_view
        step = cfg.tiles.pixel_step
        tile_hsv = coarse if step == 2 else to_hsv(every_nth_pixel(image, step), encoding)
        blue = class_mask(tile_hsv, cfg.blobs.classes.get("blue", DEFAULT_CLASSES["blue"])) > 0
        self.blue_points = sampled_tile_points(blue, intrinsics, camera, ranges, cfg.tiles)
        self.keepout.add(self.blue_points)
        self.near_floor = nearest_floor(intrinsics, camera.height)
        tiles = cfg.tiles
        check = FloorCheck(tiles.max_range, lambda d: wall_margin(d, intrinsics.fy, camera.height, tiles))
        self.coverage.update(self.grid.occupied(), self.grid.observed, (camera.x, camera.y, camera.yaw),
                             min_range=self.near_floor, check=check)

    def _sightings(self, blobs: List[Blob], intrinsics: Intrinsics, camera: CameraPose,
                   ranges: Callable[[np.ndarray], np.ndarray]) -> List[Tuple[Sighting, List[Sighting]]]:
        """The blobs' sightings within ``detection_range``, each with the sightings of the same image seen apart
        from it (localise.seen_apart: two objects), those nearest a remembered object of their class first: of
        two objects in one image, the one that is a known object claims it, and the other cannot."""
        placed = ((blob, localise(blob, intrinsics, camera, self.laser_points, self.config.localise)) for blob in blobs)
        located = [(blob, s) for blob, s in placed if s is not None and s.range <= self.config.detection_range]

        def apart_from(pair: Tuple[Blob, Sighting]) -> List[Sighting]:
            return [other[1] for other in located if other is not pair and other[1].cls == pair[1].cls
                    and seen_apart(pair, other, intrinsics, ranges, self.config.apart_radius)]

        def nearest_known(s: Sighting) -> float:
            return min((math.hypot(o.x - s.x, o.y - s.y) for o in self.memory.objects if o.cls == s.cls),
                       default=math.inf)
        return sorted(((s, apart_from((blob, s))) for blob, s in located), key=lambda item: nearest_known(item[0]))

    def _is_found(self, sighting: Sighting, camera: Optional[CameraPose] = None,
                  apart_from: Sequence[Sighting] = ()) -> bool:
        if self.config.known_object_rule == "cardinal" and camera is not None:
            direction = _quadrant(camera, sighting.x, sighting.y)
            return any(o.cls == sighting.cls and _quadrant(camera, o.x, o.y) == direction for o in self.found_objects())
        radius = self.config.memory.association_radius + self.config.found_margin
        obj = self.memory.nearest(sighting.cls, sighting.x, sighting.y, radius, self._frame, apart_from)
        return obj is not None and obj.number is not None

    # ----------------------------------------------------------------- questions

    def found_objects(self) -> List[TrackedObject]:
        return self.memory.found()

    def tile_cells(self) -> np.ndarray:
        """Centres (N, 2) m of the keepout cells, recomputed only when the layer changes."""
        if self._tile_cells_version != self.keepout.version:
            rows, cols = np.nonzero(self.keepout.mask())
            self._tile_cells = self.grid.geometry.centers_of(rows, cols).reshape(-1, 2)
            self._tile_cells_version = self.keepout.version
        return self._tile_cells

    def tile_ahead(self, pose: Pose, ahead: float = 0.35, half_width: float = 0.19) -> bool:
        """Whether a mapped or currently seen tile lies in the strip ahead of the body's front edge."""
        points = np.concatenate([self.blue_points, self.tile_cells()])
        if points.size == 0:
            return False
        x, y, yaw = pose
        c, s = math.cos(yaw), math.sin(yaw)
        dx, dy = points[:, 0] - x, points[:, 1] - y
        forward, lateral = c * dx + s * dy, -s * dx + c * dy
        front = WAFFLE.footprint_center_x + WAFFLE.length / 2.0
        return bool(np.any((forward > front - 0.05) & (forward < front + ahead) & (np.abs(lateral) < half_width)))

    def tile_side(self, pose: Pose) -> float:
        """+1 if tiles near the robot lie mostly to its left (turn right), -1 otherwise."""
        points = np.concatenate([self.blue_points, self.tile_cells()])
        if points.size == 0:
            return 1.0
        x, y, yaw = pose
        lateral = -math.sin(yaw) * (points[:, 0] - x) + math.cos(yaw) * (points[:, 1] - y)
        near = np.hypot(points[:, 0] - x, points[:, 1] - y) < 1.0
        return 1.0 if np.sum(lateral[near] > 0) >= np.sum(lateral[near] < 0) else -1.0

    def nearby_points(self, pose: Pose, radius: float = 1.5) -> np.ndarray:
        """Laser hits and tile cells within ``radius`` of the robot, in its base frame (m)."""
        points = np.concatenate([self.laser_points, self.tile_cells()])
        x, y, yaw = pose
        near = points[np.hypot(points[:, 0] - x, points[:, 1] - y) <= radius]
        c, s = math.cos(yaw), math.sin(yaw)
        dx, dy = near[:, 0] - x, near[:, 1] - y
        return np.stack([c * dx + s * dy, -s * dx + c * dy], axis=1)

    def _drivable(self) -> np.ndarray:
        """Free cells the planner would accept for the robot's centre (see explorer/reach.py)."""
        return self.reach.drivable()

    def _path_costs(self, pose: Pose) -> Optional[Tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """(costs, drivable, roomy) from ``pose`` (see explorer/reach.py)."""
        return self.reach.path_costs(pose)

    def floor_seen(self) -> np.ndarray:
        """Cells (bool grid) where no object can stand unnoticed: seen by the camera, or covered by the body
        (within ``BODY_CELLS`` of the centre's path)."""
        return self.floor_seen_and_checked()[0]

    def floor_seen_and_checked(self) -> Tuple[np.ndarray, np.ndarray]:
        """:meth:`floor_seen`, and the cells whose floor holds no unnoticed tile: checked by the camera's tile
        detector (see mapping/coverage.py: not a strip in front of a wall), or covered by the body (one driven
        mask for both)."""
        covered = driven_mask(self.grid.geometry, self.path, grow_cells=BODY_CELLS)
        return self.coverage.seen | covered, self.coverage.checked | covered

    def targets(self, pose: Pose, blacklist: Blacklist) -> List[Target]:
        """Laser frontiers and areas the camera has not seen, reachable from ``pose``, best first (see
        explorer/targets.py)."""
        return self.search.targets(pose, blacklist)

    def closed_regions(self, pose: Pose, min_gain: float = 1.0) -> List[Target]:
        """Unknown regions seen through gaps no path of the body's passes (see explorer/targets.py)."""
        return self.search.closed_regions(pose, min_gain)

    def camera_coverage(self) -> float:
        """Share (0..1) of the drivable area the camera has seen."""
        return self.coverage.fraction_of(self._drivable())

    def map_signature(self, x: float, y: float, radius: float = 1.0) -> Tuple[int, int, int]:
        """Cells observed, occupied and tiles within the square of half-side ``radius`` m round (x, y)."""
        window = self._square(x, y, radius)
        if window is None:
            return (0, 0, 0)
        return (int(np.count_nonzero(self.grid.observed[window])), int(np.count_nonzero(self.grid.occupied()[window])),
                int(np.count_nonzero(self.keepout.mask()[window])))

    def camera_unseen_mask(self) -> np.ndarray:
        """Drivable cells the camera has not seen and the body has not covered, that a path from the robot's
        latest position reaches (bool grid; reachable or not before it has a position): a room behind a slit
        is named as unreached, not counted as floor left unseen."""
        reached = self._path_costs((self.path[-1][0], self.path[-1][1], 0.0)) if self.path else None
        if reached is None:
            return self._drivable() & ~self.floor_seen()
        costs, drivable, _ = reached
        return self.unseen_floor(drivable, costs, self.floor_seen())

    def unseen_near(self, x: float, y: float, radius: float) -> float:
        """Area (m^2) of the drivable floor the camera has not seen (nor the body covered) within the square of
        half-side ``radius`` m round (x, y) m: whether a camera goal's area is still there when the targets miss
        it for a cycle."""
        window = self._square(x, y, radius)
        if window is None:
            return 0.0
        unseen = self._drivable()[window] & ~self.floor_seen()[window]
        return float(np.count_nonzero(unseen)) * self.grid.geometry.resolution ** 2

    def _square(self, x: float, y: float, radius: float) -> Optional[Tuple[slice, slice]]:
        """The grid window (rows, cols) of the square of half-side ``radius`` m round (x, y) m; None off the grid."""
        geometry = self.grid.geometry
        row, col = geometry.cell_of(x, y)
        reach = int(np.ceil(radius / geometry.resolution))
        r0, r1 = max(0, row - reach), min(geometry.height, row + reach + 1)
        c0, c1 = max(0, col - reach), min(geometry.width, col + reach + 1)
        return None if r0 >= r1 or c0 >= c1 else (slice(r0, r1), slice(c0, c1))

    @staticmethod
    def unseen_floor(drivable: np.ndarray, costs: np.ndarray, seen: np.ndarray) -> np.ndarray:
        """Drivable cells a path reaches (``costs`` finite) that are not ``seen`` (bool grid)."""
        return drivable & ~seen & np.isfinite(costs)

    def camera_unseen_m2(self) -> float:
        """Area (m^2) of the drivable floor the camera has not seen."""
        return float(np.count_nonzero(self.camera_unseen_mask())) * self.grid.geometry.resolution ** 2


def _quadrant(camera: CameraPose, x: float, y: float) -> int:
    """Which cardinal direction (0 east, 1 north, 2 west, 3 south) the point (x, y) lies in from the camera."""
    return int(round(math.atan2(y - camera.y, x - camera.x) / (math.pi / 2))) % 4
