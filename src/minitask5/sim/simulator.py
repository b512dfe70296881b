"""The whole simulated robot: drive, collisions, tile entries, odometry, laser and camera.

Time advances in fixed physics steps (``physics_dt`` s of sim time); sensors are sampled
on demand by the caller at their own rates. Poses are in ``map`` (true) or ``odom``
(odometry, which drifts). Every random source is drawn from one seed.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from minitask5.common.geometry import wrap_angle
from minitask5.robot import WAFFLE
from minitask5.scan import compose
from minitask5.sim.camera import Camera, CameraConfig
from minitask5.sim.contacts import CONTACT_MARGIN, BodyContacts
from minitask5.sim.coverage import LaserCoverage, world_geometry
from minitask5.sim.drive import BodyState, DriveLimits, integrate_pose, ramp_velocities
from minitask5.sim.faults import FaultConfig, Faults
from minitask5.sim.laser import Laser, LaserConfig
from minitask5.sim.scene import build_scene
from minitask5.world import World


@dataclass(frozen=True)
class OdometryNoise:
    """Odometry error: per-step relative noise on distance and turn, a yaw random walk (rad/sqrt(s)), and
    systematic scale errors (shares) on distance and turn, as a wheel radius or wheel base a little off gives,
    and a curvature error (rad/m of odometry turn per metre driven), as wheels of unequal diameter give."""

    linear: float = 0.01
    angular: float = 0.02
    yaw_drift: float = 0.001
    linear_scale_error: float = 0.0
    angular_scale_error: float = 0.0
    curvature_error: float = 0.0


@dataclass(frozen=True)
class SimConfig:
    """Everything the simulated robot needs besides the world."""

    physics_dt: float = 0.01  # s
    laser: LaserConfig = field(default_factory=LaserConfig)
    camera: CameraConfig = field(default_factory=CameraConfig)
    drive: DriveLimits = field(default_factory=DriveLimits)
    odometry_noise: OdometryNoise = field(default_factory=OdometryNoise)
    faults: FaultConfig = field(default_factory=FaultConfig)
    seed: int = 0


@dataclass
class Event:
    """A collision or tile entry: sim time (s), true base_footprint position (m, map), what was hit."""

    time: float
    x: float
    y: float
    what: str

    def as_dict(self) -> Dict[str, Any]:
        return {"time": round(self.time, 3), "x": round(self.x, 3), "y": round(self.y, 3), "what": self.what}


class Simulator:
    """A TurtleBot3 waffle in a world, stepped in sim time."""

    def __init__(self, world: World, config: SimConfig = SimConfig()):
        self.world = world
        self.config = config
        self.scene = build_scene(world)
        self.contacts = BodyContacts(self.scene)
        self.laser = Laser(self.scene, config.laser)
        self.camera = Camera(self.scene, config.camera)
        self.coverage = LaserCoverage(world_geometry(world))
        streams = np.random.SeedSequence(config.seed).spawn(4)  # a fourth stream leaves the first three as they were
        self.laser_rng, self.camera_rng, self.odom_rng, fault_rng = (np.random.default_rng(s) for s in streams)
        self.faults = Faults(config.faults, fault_rng)
        spawn = world.robot_pose
        self.body = BodyState(spawn.x, spawn.y, spawn.yaw)
        self.odom = BodyState(0.0, 0.0, 0.0)  # odometry starts at the odom origin
        self.time = 0.0
        self.path_length = 0.0
        self.max_odom_error = 0.0  # m: farthest odometry (from the spawn) has been from the true position
        self.collisions: List[Event] = []
        self.tile_entries: List[Event] = []
        self._command = (0.0, 0.0)
        self._command_time = -math.inf
        self._in_contact = False
        self._inside_tiles = self.contacts.tiles_touched(spawn.x, spawn.y, spawn.yaw)
        blocked = self.contacts.solid_touched(spawn.x, spawn.y, spawn.yaw, 0.0)
        if blocked is not None:
            raise ValueError(f"{world.source}: robot: field 'pose': the waffle at the spawn overlaps {blocked}")

    # ----------------------------------------------------------------- commands and motion

    def command(self, v: float, w: float) -> None:
        """Set the body velocity command (m/s, rad/s), as a /cmd_vel message does, at the current time."""
        v, w = float(v), float(w)
        self._command = (v if math.isfinite(v) else 0.0, w if math.isfinite(w) else 0.0)
        self._command_time = self.time

    def step(self) -> None:
        """Advance the simulation by one physics step."""
        dt = self.config.physics_dt
        limits = self.config.drive
        cmd_v, cmd_w = self._command
        if self.time - self._command_time > limits.cmd_timeout:
            cmd_v, cmd_w = 0.0, 0.0
        ramp_velocities(self.body, cmd_v, cmd_w, dt, limits)
        start = (self.body.x, self.body.y, self.body.yaw)
        slip = self.faults.motion_factor(self.time)  # < 1: the wheels turn in full, the body lags
        fraction, hit, near = self.contacts.free_fraction(start, self.body.v * slip, self.body.w * slip, dt)
        x, y, yaw = integrate_pose(*start, self.body.v * slip, self.body.w * slip, fraction * dt)
        self.path_length += math.hypot(x - start[0], y - start[1])
        self._integrate_odometry(self.body.v * fraction, self.body.w * fraction, dt)
        self.body.x, self.body.y, self.body.yaw = x, y, yaw
        if hit is not None:
            self.body.v = self.body.w = 0.0  # stopped at contact
        self.time += dt
        self.max_odom_error = max(self.max_odom_error, self.odom_error())
        self._update_contacts(hit, near)
        self._update_tiles()

    def _update_contacts(self, hit: Optional[str], near: bool) -> None:
        touching = hit
        if touching is None and near:
            touching = self.contacts.solid_touched(self.body.x, self.body.y, self.body.yaw, CONTACT_MARGIN)
        if touching and not self._in_contact:
            self.collisions.append(Event(self.time, self.body.x, self.body.y, touching))
        self._in_contact = touching is not None

    def _update_tiles(self) -> None:
        inside = self.contacts.tiles_touched(self.body.x, self.body.y, self.body.yaw)
        for index in np.flatnonzero(inside & ~self._inside_tiles):
            self.tile_entries.append(Event(self.time, self.body.x, self.body.y, f"tile {int(index)}"))
        self._inside_tiles = inside

    def _integrate_odometry(self, v: float, w: float, dt: float) -> None:
        noise = self.config.odometry_noise
        n_lin, n_ang, n_drift = self.odom_rng.standard_normal(3)
        v_odom = v * (1.0 + noise.linear_scale_error + noise.linear * n_lin)
        w_odom = w * (1.0 + noise.angular_scale_error + noise.angular * n_ang)
        w_odom += noise.yaw_drift * n_drift / math.sqrt(dt) * (v != 0 or w != 0) + noise.curvature_error * v
        self.odom.x, self.odom.y, self.odom.yaw = integrate_pose(self.odom.x, self.odom.y, self.odom.yaw,
                                                                 v_odom, w_odom, dt)
        self.odom.v, self.odom.w = v_odom, w_odom

    # ----------------------------------------------------------------- sensors

    def sensor_pose(self, offset: Tuple[float, float, float]) -> Tuple[float, float, float]:
        """Map pose (x, y, yaw) of a sensor mounted at ``offset`` (x, y, z in base_link) on the true body."""
        c, s = math.cos(self.body.yaw), math.sin(self.body.yaw)
        return self.body.x + c * offset[0] - s * offset[1], self.body.y + s * offset[0] + c * offset[1], self.body.yaw

    def scan(self) -> np.ndarray:
        """A laser scan (float32 ranges, m) from the true base_scan pose."""
        x, y, yaw = self.sensor_pose(WAFFLE.scan_xyz)
        return self.laser.scan(x, y, yaw, self.laser_rng)

    def image(self) -> np.ndarray:
        """An rgb8 camera image (H, W, 3) from the true camera_rgb_frame pose."""
        x, y, yaw = self.sensor_pose(WAFFLE.camera_xyz)
        return self.camera.render(x, y, WAFFLE.camera_height, yaw, self.camera_rng)

    def published_scan(self) -> Optional[np.ndarray]:
        """The scan as the faults let it out: None when it is lost, else ranges with any bad beams. The beams
        that got out mark the floor the laser truly looked at (:attr:`coverage`)."""
        ranges = self.faults.scan(self.scan(), self.time)
        if ranges is not None:
            self._mark_coverage(ranges)
        return ranges

    def _mark_coverage(self, ranges: np.ndarray) -> None:
        """Mark the floor the beams of ``ranges``, just cast from the true laser pose, crossed."""
        pose = self.sensor_pose(WAFFLE.scan_xyz)
        if not self.coverage.due(pose):
            return
        cfg = self.config.laser
        with np.errstate(invalid="ignore"):
            returned = np.isfinite(ranges) & (ranges >= cfg.range_min) & (ranges <= cfg.range_max)
        open_beams = ~returned & self.laser.open_beams  # nothing within range_max (not a lost return)
        lengths = np.where(returned, np.nan_to_num(ranges), np.where(open_beams, cfg.range_max, 0.0))
        self.coverage.add(pose, self.laser.beam_angles, lengths)

    def published_image(self) -> Optional[np.ndarray]:
        """The image as the faults let it out: None when it is lost, else a fresh, frozen or dark frame."""
        return self.faults.image(self.image(), self.time)

    def odom_error(self) -> float:
        """How far (m) the pose odometry gives, placed at the spawn, is from the true position now."""
        spawn = self.world.robot_pose
        x, y, _ = compose((spawn.x, spawn.y, spawn.yaw), (self.odom.x, self.odom.y, self.odom.yaw))
        return math.hypot(x - self.body.x, y - self.body.y)

    def map_to_odom(self) -> Tuple[float, float, float]:
        """The transform map -> odom (x, y, yaw) that makes map -> base_footprint the true pose."""
        yaw = self.body.yaw - self.odom.yaw
        c, s = math.cos(yaw), math.sin(yaw)
        x = self.body.x - (c * self.odom.x - s * self.odom.y)
        y = self.body.y - (s * self.odom.x + c * self.odom.y)
        return x, y, wrap_angle(yaw)

    # ----------------------------------------------------------------- statistics

    def stats(self, with_coverage: bool = False) -> Dict[str, Any]:
        """What happened so far, as JSON-ready data (sim time s, path m, counts and event lists); with
        ``with_coverage`` also ``laser_seen``, the floor the laser truly looked at (sim/coverage.py)."""
        stats = {
            "world": self.world.name,
            "seed": self.config.seed,
            "sim_time_s": round(self.time, 3),
            "path_length_m": round(self.path_length, 3),
            "collisions": len(self.collisions),
            "tile_entries": len(self.tile_entries),
            "pose": [round(self.body.x, 3), round(self.body.y, 3), round(self.body.yaw, 4)],
            "contacts": [e.as_dict() for e in self.collisions],
            "entries": [e.as_dict() for e in self.tile_entries],
            "faults": self.faults.stats(),
            "odom_error_m": round(self.odom_error(), 3),
            "max_odom_error_m": round(self.max_odom_error, 3),
        }
        if with_coverage:
            stats["laser_seen"] = self.coverage.as_dict()
        return stats
