"""The simulator node's parameters, and how they become a :class:`SimConfig`."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, List, Tuple

from minitask5.common.params import ParamSpec
from minitask5.sim.camera import CameraConfig
from minitask5.sim.drive import DriveLimits
from minitask5.sim.faults import FaultConfig
from minitask5.sim.laser import LaserConfig
from minitask5.sim.simulator import OdometryNoise, SimConfig

P = ParamSpec
SIM_PARAMS: Tuple[ParamSpec, ...] = (
    P("world", str, "comp4034_training", "-", "World to simulate: a bare name from worlds/ or a path."),
    P("seed", int, 0, "-", "Seed of every random source (sensor noise, odometry drift, lighting).", 0),
    P("speed", float, 1.0, "x", "Real-time factor; 0 runs as fast as the machine and ~sync_topics allow.", 0.0),
    P("time_limit", float, 0.0, "s", "Sim time after which the node exits (0: never).", 0.0),
    P("physics_rate", float, 100.0, "Hz", "Physics steps per sim second; /clock is published at this rate.",
      10.0, 1000.0),
    P("odom_rate", float, 30.0, "Hz", "Rate of /odom and the odom -> base_footprint transform.", 1.0, 1000.0),
    P("laser_rate", float, 5.0, "Hz", "Rate of /scan (the LDS-01 turns at 5 Hz).", 0.1, 100.0),
    P("laser_range_min", float, 0.12, "m", "Nearest range the laser reports.", 0.0),
    P("laser_range_max", float, 3.5, "m", "Farthest range the laser reports.", 0.1),
    P("laser_noise_std", float, 0.01, "m", "Standard deviation of Gaussian range noise.", 0.0),
    P("laser_noise_relative", float, 0.0, "-", "Range noise std as a share of the range, where larger than "
      "laser_noise_std (the LDS-01's data sheet: +-3.5 % beyond 0.5 m).", 0.0, 0.5),
    P("laser_no_return_zero", bool, False, "-", "Report beams with no return as 0.0 instead of inf (the LDS-01 "
      "driver does)."),
    P("laser_dropout", float, 0.0, "-", "Share of returns lost on any surface (read as no return).", 0.0, 1.0),
    P("laser_dark_dropout", float, 0.0, "-", "Extra share of returns lost from a black surface at the laser's "
      "range, falling with the surface's brightness and the square of the range.", 0.0, 1.0),
    P("laser_grazing_dropout", float, 0.0, "-", "Extra share of returns lost at grazing incidence, rising from "
      "0 at 60 deg off the surface's normal to this at 90 deg.", 0.0, 1.0),
    P("camera_rate", float, 10.0, "Hz", "Rate of camera images (0 disables the camera).", 0.0, 100.0),
    P("camera_width", int, 640, "px", "Image width.", 16, 4096),
    P("camera_height", int, 480, "px", "Image height.", 16, 4096),
    P("camera_hfov", float, 1.085, "rad", "Horizontal field of view (RealSense R200 colour).", 0.1, 3.0),
    P("camera_transport", str, "raw", "-", "raw: sensor_msgs/Image (rgb8) on camera/rgb/image_raw, as Gazebo's "
      "camera; compressed: only sensor_msgs/CompressedImage (JPEG) on camera/rgb/image_raw/compressed, as the "
      "Waffle Pi's raspicam_node sends.", choices=("raw", "compressed")),
    P("camera_jpeg_quality", int, 80, "-", "JPEG quality of compressed images.", 1, 100),
    P("camera_noise_std", float, 0.0, "0-255", "Standard deviation of per-pixel Gaussian noise.", 0.0),
    P("camera_lighting_variation", float, 0.0, "-", "Frame brightness varies within +- this fraction.",
      0.0, 0.9),
    P("max_linear_accel", float, 1.0, "m/s^2", "Linear acceleration limit of the drive.", 0.01),
    P("max_angular_accel", float, 4.0, "rad/s^2", "Angular acceleration limit of the drive.", 0.01),
    P("cmd_vel_timeout", float, 0.5, "s", "Stop when no /cmd_vel arrived for this long (sim time).", 0.01),
    P("odom_linear_noise", float, 0.01, "-", "Relative noise on each step's distance in odometry.", 0.0),
    P("odom_angular_noise", float, 0.02, "-", "Relative noise on each step's turn in odometry.", 0.0),
    P("odom_yaw_drift", float, 0.001, "rad/sqrt(s)", "Random-walk yaw drift of odometry while moving.", 0.0),
    P("odom_linear_scale_error", float, 0.0, "-", "Odometry counts this share more distance than driven (a "
      "wheel radius a little off; real waffles drift 1-3 % of the distance).", -0.5, 0.5),
    P("odom_angular_scale_error", float, 0.0, "-", "Odometry counts this share more turn than turned (a wheel "
      "base a little off: a few degrees per turn).", -0.5, 0.5),
    P("odom_curvature_error", float, 0.0, "rad/m", "Odometry turns this much per metre driven straight (wheels of "
      "unequal diameter: 0.5 % on a waffle gives about 0.017 rad/m).", -1.0, 1.0),
    P("localization", str, "perfect", "-", "perfect: map -> odom corrects drift at once; lagged: every "
      "localization_period s, held in between (as AMCL does); odometry: map -> odom stays at the spawn (drift "
      "is never corrected); none: no map frame (a robot without a localiser).",
      choices=("perfect", "lagged", "odometry", "none")),
    P("localization_period", float, 2.0, "s", "Time between two corrections with localization lagged.", 0.0),
    # faults (all off by default; drawn from ~seed)
    P("fault_scan_drop", float, 0.0, "-", "Share of scans never published.", 0.0, 1.0),
    P("fault_scan_bad_beams", float, 0.0, "-", "Share of beams in a published scan replaced by NaN or +inf.", 0.0, 1.0),
    P("fault_scan_blackout_every", float, 0.0, "s", "Mean time between laser blackouts (no scans at all; 0: never).",
      0.0),
    P("fault_scan_blackout_duration", float, 2.0, "s", "Length of a laser blackout.", 0.0),
    P("fault_camera_drop", float, 0.0, "-", "Share of camera frames never published.", 0.0, 1.0),
    P("fault_camera_freeze_every", float, 0.0, "s", "Mean time between camera freezes (the last frame repeated; "
      "0: never).", 0.0),
    P("fault_camera_freeze_duration", float, 3.0, "s", "Length of a camera freeze.", 0.0),
    P("fault_camera_dark_every", float, 0.0, "s", "Mean time between dark camera spells (0: never).", 0.0),
    P("fault_camera_dark_duration", float, 3.0, "s", "Length of a dark spell.", 0.0),
    P("fault_camera_dark_factor", float, 0.15, "-", "Brightness multiplier during a dark spell.", 0.0, 1.0),
    P("fault_slip_every", float, 0.0, "s", "Mean time between wheel slips (the body lags, odometry does not; "
      "0: never).", 0.0),
    P("fault_slip_duration", float, 1.0, "s", "Length of a wheel slip.", 0.0),
    P("fault_slip_factor", float, 0.3, "-", "Share of the commanded motion the body makes while slipping.", 0.0, 1.0),
    P("fault_error_every", float, 0.0, "s", "A step of the node's loop raises an exception every this many s of "
      "sim time, to see that the simulation goes on (0: never).", 0.0),
    P("stats_path", str, "", "-", "Where to write the final statistics JSON on shutdown ('' for nowhere)."),
    P("sync_topics", list, [], "-", "std_msgs/Header heartbeat topics of the nodes that sim time must not "
      "outrun (each node's decision cycle)."),
    P("sync_lag", float, 0.12, "s", "How far sim time may run ahead of the slowest heartbeat (raised to a "
      "node's cycle period + 0.02 s where that is more); a little over the nodes' period keeps them in "
      "lockstep with sim time, more runs faster but lets each command act up to this late.", 0.0),
    P("sync_timeout", float, 2.0, "s (wall)", "A heartbeat silent this long is no longer waited for.", 0.1),
    P("sync_startup_timeout", float, 30.0, "s (wall)", "How long to wait for a synced node's first heartbeat, "
      "and before the first step for every subscriber of the simulator's topics (and publisher of cmd_vel) to "
      "connect.", 0.1),
)


@dataclass(frozen=True)
class NodeSettings:
    """What the ROS node needs beyond :class:`SimConfig`: rates (Hz), pacing and outputs."""

    world: str
    speed: float
    time_limit: float
    odom_rate: float
    laser_rate: float
    camera_rate: float
    camera_transport: str
    camera_jpeg_quality: int
    localization: str
    localization_period: float
    stats_path: str
    sync_topics: List[str]
    sync_lag: float
    sync_timeout: float
    sync_startup_timeout: float


def sim_config(values: Dict[str, Any]) -> Tuple[SimConfig, NodeSettings]:
    """Split validated parameter ``values`` into the core's config and the node's settings."""
    laser = LaserConfig(range_min=values["laser_range_min"], range_max=values["laser_range_max"],
                        noise_std=values["laser_noise_std"], noise_relative=values["laser_noise_relative"],
                        no_return_zero=values["laser_no_return_zero"], dropout=values["laser_dropout"],
                        dark_dropout=values["laser_dark_dropout"], grazing_dropout=values["laser_grazing_dropout"])
    if laser.range_max <= laser.range_min:
        raise ValueError(f"parameter ~laser_range_max ({laser.range_max}) must exceed ~laser_range_min "
                         f"({laser.range_min})")
    camera = CameraConfig(width=values["camera_width"], height=values["camera_height"],
                          hfov=values["camera_hfov"], noise_std=values["camera_noise_std"],
                          lighting_variation=values["camera_lighting_variation"])
    drive = DriveLimits(linear_accel=values["max_linear_accel"], angular_accel=values["max_angular_accel"],
                        cmd_timeout=values["cmd_vel_timeout"])
    noise = OdometryNoise(values["odom_linear_noise"], values["odom_angular_noise"], values["odom_yaw_drift"],
                          values["odom_linear_scale_error"], values["odom_angular_scale_error"],
                          values["odom_curvature_error"])
    faults = FaultConfig(**{name[len("fault_"):]: values[name] for name in values if name.startswith("fault_")})
    config = SimConfig(physics_dt=1.0 / values["physics_rate"], laser=laser, camera=camera, drive=drive,
                       odometry_noise=noise, faults=faults, seed=values["seed"])
    settings = NodeSettings(
        world=values["world"], speed=values["speed"], time_limit=values["time_limit"],
        odom_rate=values["odom_rate"], laser_rate=values["laser_rate"], camera_rate=values["camera_rate"],
        camera_transport=values["camera_transport"], camera_jpeg_quality=values["camera_jpeg_quality"],
        localization=values["localization"], localization_period=values["localization_period"],
        stats_path=values["stats_path"],
        sync_topics=[str(t) for t in values["sync_topics"]], sync_lag=values["sync_lag"],
        sync_timeout=values["sync_timeout"], sync_startup_timeout=values["sync_startup_timeout"])
    return config, settings
