"""In-process missions: the simulator core, the ROS-free mission and the navigator core stepped in one process.

``evaluate --engine inprocess`` runs a mission this way: no roscore, no transport, sim time advanced
one physics step at a time, every output produced when it is due at the rates the nodes use
(laser, camera and odometry as config/sim.yaml says, the explorer's ``~rate``, the navigator's
``~controller_frequency``, the explorer's map and keepout handed to the navigator's costmap once a
second and on change, as ``~map`` and ``~keepout`` are published). The same seed gives the same
mission, byte for byte. It stands for mission.launch with ``~keepout_margin`` 0 and either profile:
poses come as the tf tree would give them (frames.py: the true ones with the Gazebo profile's perfect
localiser; with tb3_real's none, the explorer's own scan matching on drifting odometry), and with
``camera_transport: compressed`` each image is a JPEG round trip, as the explorer decodes it. The ROS
engine stays the reference: what ROS adds is transport (latency, message order), which this engine
leaves out.

Poses (x, y m, yaw rad) are in the map frame; times in sim seconds.
"""
from __future__ import annotations

import argparse
import json
import logging
import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, List, NamedTuple, Optional, Tuple

import cv2
import numpy as np
import yaml

from minitask5.explorer.behaviours import Command
from minitask5.explorer.mission import (CycleInput, ImageInput, Mission, Names, PlacedScan, ScanInput,
                                        summary_lines)
from minitask5.evaluation.frames import InProcessFrames
from minitask5.evaluation.results import MATCH_RADIUS
from minitask5.evaluation.scoring import score_objects
from minitask5.explorer.settings import EXPLORER_PARAMS
from minitask5.common.files import package_path, write_atomic
from minitask5.common.geometry import Pose
from minitask5.common.gridgeom import GridGeometry
from minitask5.logs import ThrottledLog
from minitask5.maps import GridMap, rasterize_world
from minitask5.navigation.costmap import Costmap
from minitask5.navigation.navigator import Navigator, Status
from minitask5.navigation.sensing import NearPoints, mark_scan
from minitask5.navigation.settings import NAV_PARAMS, navigator_config
from minitask5.common.params import ParamSpec, read_params
from minitask5.perception.camera_model import CameraPose, Intrinsics
from minitask5.robot import WAFFLE
from minitask5.scan import ScanPoints, classify_scan, zero_means_no_return
from minitask5.sim.camera import encode_jpeg
from minitask5.sim.settings import SIM_PARAMS, sim_config
from minitask5.sim.simulator import Simulator
from minitask5.world import World, WorldError, open_world

CONFIG_DIR = package_path("config")
MAP_PERIOD = 1.0  # s between the explorer's ~map publications (explorer_outputs.MAP_PERIOD)
LOG = logging.getLogger("minitask5.inprocess")


def load_values(specs: Tuple[ParamSpec, ...], *files: Optional[Path], **given: Any) -> Dict[str, Any]:
    """A node's parameters as roslaunch would set them: YAML ``files`` loaded in order, then ``given``."""
    values: Dict[str, Any] = {}
    for path in files:
        if path is not None:
            values.update(yaml.safe_load(Path(path).read_text(encoding="utf-8")) or {})
    values.update(given)
    return read_params(specs, lambda name, default: values.get(name[1:], default), source="in-process mission",
                       present=values.keys())


class LatestScan(NamedTuple):
    """The latest scan as the nodes get it: classified points, stamp (sim s), where the laser was (odometry and
    true poses) and the raw ranges."""

    points: ScanPoints
    stamp: float
    odom_pose: Pose
    true_pose: Pose
    ranges: np.ndarray


@dataclass
class GoalLink:
    """The move_base action between the mission and the navigator core, as the explorer's client sees it."""

    navigator: Navigator
    active: bool = False  # a goal was sent and its result not yet read
    status: str = "idle"

    def send(self, goal: Pose, now: float) -> None:
        self.navigator.set_goal(goal[0], goal[1], goal[2], now)
        self.active, self.status = True, "active"

    def cancel(self, now: float) -> None:
        if self.active:
            self.navigator.cancel(now)
            self.active, self.status = False, "idle"

    def finished(self, status: Status) -> None:
        self.status = "succeeded" if status == Status.SUCCEEDED else "aborted"

    def state(self) -> str:
        """As explorer_outputs.Commands.goal_state: idle, active, or the result once (then idle)."""
        if not self.active:
            return "idle"
        if self.status != "active":
            self.active = False
        return self.status


class InProcessMission:
    """One mission: ``sim``, ``explorer`` and ``navigator`` parameter values as the nodes would read them."""

    def __init__(self, world: World, sim_values: Dict[str, Any], explorer_values: Dict[str, Any],
                 navigator_values: Dict[str, Any], navigator_map: Optional[GridMap] = None,
                 explorer_map: Optional[GridMap] = None, log: logging.Logger = LOG):
        config, self.settings = sim_config(sim_values)
        self.world = world
        self.sim = Simulator(world, config)
        start = tuple(explorer_values[f"initial_pose_{axis}"] for axis in "xya")
        self.frames = InProcessFrames(self.sim, self.settings.localization, self.settings.localization_period,
                                      explorer_values["localise"], start, explorer_values["localise_reach"])
        self.clock = 0.0
        throttled = ThrottledLog(log.info, log.warning, log.error, lambda: self.clock)
        self.mission = Mission(explorer_values, throttled, Names())
        self.p, self.np = explorer_values, navigator_values
        nav_config, costmap_config = navigator_config(navigator_values)
        self.costmap = Costmap(costmap_config)
        self._near_points = NearPoints()
        self.navigator = Navigator(self.costmap, nav_config, log=log.info)
        self.goal = GoalLink(self.navigator)
        self.navigator_map = navigator_map  # a prebuilt map for the navigator, as navigator_map:= does
        if navigator_map is not None:
            self.costmap.set_static(navigator_map.data, GridGeometry(
                navigator_map.resolution, navigator_map.origin[0], navigator_map.origin[1], navigator_map.width,
                navigator_map.height))
        if explorer_map is not None:  # mission_map.launch: the explorer starts its grid from /map
            self.mission.model.seed_map(explorer_map)
            if self.frames.matcher is not None:
                self.frames.matcher.seed(self.mission.model.grid)
        cam = config.camera
        self.intrinsics = Intrinsics.from_k([cam.fx, 0.0, cam.cx, 0.0, cam.fx, cam.cy, 0.0, 0.0, 1.0],
                                            cam.width, cam.height)
        self._scan: Optional[LatestScan] = None
        self._laser_pose: Optional[Pose] = None  # the latest scan's laser pose in the map frame, once placed
        self._scan_to_mission = self._scan_to_navigator = False  # a new scan not yet taken
        self._image: Optional[Tuple[np.ndarray, Pose, Pose]] = None  # pixels, the camera's odometry and true poses
        self._pose: Optional[Pose] = None  # at the latest odometry tick
        self._command: Optional[Tuple[float, float]] = None  # the latest cmd_vel, applied at the next step
        self._explorer_drove = self._navigator_drove = False
        self._keepout_version = -1
        self._last_map = -math.inf
        self.spent: Dict[str, float] = {"physics": 0.0}  # wall s per part (`benchmark mission` prints them)

    def run(self, time_limit: float, wall_limit: float = math.inf, until_found: bool = False
            ) -> Tuple[Dict[str, Any], Dict[str, Any]]:
        """Step until the mission is over, sim time passes ``time_limit`` (+5 s for the report), or ``wall_limit``
        wall seconds pass, or with ``until_found`` the explorer has found every object of the world (checked each
        sim second against the truth: the evaluator ends the mission, finished ``all_found``, for studies of the
        time to all objects that need nothing after it); returns the report and the simulator's statistics."""
        s = self.settings
        periods = {"odom": 1.0 / s.odom_rate, "scan": 1.0 / s.laser_rate,
                   "camera": 1.0 / s.camera_rate if s.camera_rate > 0 else math.inf,
                   "explorer": 1.0 / self.p["rate"], "navigator": 1.0 / self.np["controller_frequency"]}
        handlers = {"odom": self._odom, "scan": self._laser, "camera": self._camera, "explorer": self._explorer,
                    "navigator": self._navigator_cycle}
        if until_found:
            periods["truth"], handlers["truth"] = 1.0, self._all_found
        due = {name: 0.0 for name in periods}
        spent = self.spent
        spent.update({name: spent.get(name, 0.0) for name in handlers})
        started, over = time.monotonic(), False
        while not over and self.sim.time < time_limit + 5.0 and time.monotonic() - started < wall_limit:
            if self._command is not None:
                self.sim.command(*self._command)
                self._command = None
            tick = time.perf_counter()
            self.sim.step()
            spent["physics"] += time.perf_counter() - tick
            self.clock = now = self.sim.time
            for name, handler in handlers.items():
                if now + 1e-9 >= due[name]:
                    due[name] += periods[name] * max(1, math.floor((now + 1e-9 - due[name]) / periods[name]) + 1)
                    tick = time.perf_counter()
                    over = handler(now) or over
                    spent[name] += time.perf_counter() - tick
        if self.mission.finished is None:
            self.mission.finished = "time_limit" if self.sim.time >= time_limit else "shutdown"
        return self.mission.report_data(self.clock), self.sim.stats()

    def _all_found(self, now: float) -> bool:
        """Whether every object of the world is among the explorer's found ones (then the mission ends)."""
        found = [{"class": o.cls, "x": o.x, "y": o.y} for o in self.mission.model.found_objects()]
        if len(found) < len(self.world.objects) or not score_objects(self.world, found, MATCH_RADIUS).all_found:
            return False
        self.mission.finished = "all_found"
        return True

    # ----------------------------------------------------------------- the sensors

    def _odom(self, now: float) -> bool:
        self._pose = self.frames.sensor()  # map -> base_footprint as tf gives it at this odometry tick
        return False

    def _laser(self, now: float) -> bool:
        ranges = self.sim.published_scan()
        if ranges is None:
            return False  # dropped (fault injection)
        cfg = self.sim.config.laser  # its layout is checked when the simulator is made
        points = classify_scan(ranges, cfg.angle_min, cfg.angle_increment, cfg.range_min, cfg.range_max,
                               zero_no_return=zero_means_no_return(ranges, self.p["no_return_zero"]))
        self._scan = LatestScan(points, now, self.frames.odom_pose(WAFFLE.scan_xyz),
                                self.sim.sensor_pose(WAFFLE.scan_xyz), ranges)
        self._laser_pose = None
        self._scan_to_mission = self._scan_to_navigator = True
        return False

    def _camera(self, now: float) -> bool:
        pixels = self.sim.published_image()
        if pixels is not None:
            if self.settings.camera_transport == "compressed":
                pixels = jpeg_round_trip(pixels, self.settings.camera_jpeg_quality)
            self._image = (pixels, self.frames.odom_pose(WAFFLE.camera_xyz), self.sim.sensor_pose(WAFFLE.camera_xyz))
        return False

    def _image_input(self) -> Optional[ImageInput]:
        """The latest image, placed where the camera was with the correction of now (as MapFrame.camera)."""
        if self._image is None:
            return None
        pixels, odom_pose, true_pose = self._image
        self._image = None
        x, y, yaw = self.frames.as_tf(odom_pose, true_pose)
        return ImageInput(pixels, self.intrinsics, CameraPose(x, y, yaw, WAFFLE.camera_height))

    def _placed_laser(self) -> Optional[Pose]:
        """The latest scan's laser pose in the map frame (matched once, when the explorer takes the scan)."""
        if self._scan is None:
            return None
        if self._laser_pose is None:
            scan = self._scan
            self._laser_pose = self.frames.laser_for_scan(scan.odom_pose, scan.true_pose, scan.points)
        return self._laser_pose

    def _navigator_laser(self) -> Pose:
        """The latest scan's laser pose as the navigator's tf lookup gives it: the correction of now."""
        assert self._scan is not None
        return self.frames.as_tf(self._scan.odom_pose, self._scan.true_pose)

    # ----------------------------------------------------------------- the explorer

    def _explorer(self, now: float) -> bool:
        inp = CycleInput(now=now, pose=self._pose, goal_state=self.goal.state())
        if self._scan is not None:
            points, stamp, ranges = self._scan.points, self._scan.stamp, self._scan.ranges
            inp.scan = ScanInput(points, self.sim.config.laser.range_max, now - stamp)
            if self._pose is not None and inp.scan.age <= self.p["scan_timeout"] and self._scan_to_mission:
                self._scan_to_mission = False
                cfg = self.sim.config.laser
                grid = self.mission.grid_points(ranges, cfg.angle_min, cfg.angle_increment, cfg.range_min,
                                                cfg.range_max, stamp)
                inp.placed = PlacedScan(self._placed_laser(), points, grid, stamp)
        if self._pose is not None:
            inp.image = self._image_input()
        out = self.mission.step(inp)
        self._apply(out.command, now)
        if out.behaviour is not None:
            self._hand_over_maps(now)
        if out.finished is not None:
            for line in summary_lines(self.mission.report_data(now)):
                LOG.info(line)
        return out.over

    def _apply(self, command: Command, now: float) -> None:
        if command.cancel:
            self.goal.cancel(now)
        if command.goal is not None:
            self.goal.send(command.goal, now)
        if command.drive is not None and (command.drive != (0.0, 0.0) or self._explorer_drove):
            self._command = command.drive
            self._explorer_drove = command.drive != (0.0, 0.0)

    def _hand_over_maps(self, now: float) -> None:
        """The explorer's grid to the navigator's static layer once a second, its keepout on change."""
        model = self.mission.model
        if self.navigator_map is None and now - self._last_map >= MAP_PERIOD:
            self._last_map = now
            self.costmap.set_static(model.grid.to_int8(), model.grid.geometry)
        if model.keepout.version != self._keepout_version:
            self._keepout_version = model.keepout.version
            self.costmap.set_keepout(model.keepout.to_int8(), model.grid.geometry)

    # ----------------------------------------------------------------- the navigator

    def _navigator_cycle(self, now: float) -> bool:
        pose, points, clearance, fresh = self._pose, np.zeros((0, 2)), 0.0, False
        if self._scan is not None:
            scan, stamp = self._scan.points, self._scan.stamp
            fresh = now - stamp <= self.np["scan_timeout"]
            if self._scan_to_navigator:
                self._scan_to_navigator = False
                mark_scan(self.costmap, self._navigator_laser(), scan, self.np["raytrace_range"])
            scan_in_base = (WAFFLE.scan_xyz[0], WAFFLE.scan_xyz[1], 0.0)
            points, clearance = self._near_points(scan, scan_in_base, self.costmap, pose)
        out = self.navigator.update(now, pose, points, clearance)
        if not self.goal.active or self.goal.status != "active":
            return False
        v, w = (out.v, out.w) if fresh else (0.0, 0.0)
        moving = v != 0.0 or w != 0.0
        if moving or self._navigator_drove:
            self._command = (v, w)
        self._navigator_drove = moving
        if out.status in (Status.SUCCEEDED, Status.ABORTED):
            self.goal.finished(out.status)
        return False


def jpeg_round_trip(pixels: np.ndarray, quality: int) -> np.ndarray:
    """An RGB image as the explorer gets it through CompressedImage: JPEG at ``quality``, decoded again."""
    encoded = np.frombuffer(encode_jpeg(pixels, quality), dtype=np.uint8)
    return cv2.cvtColor(cv2.imdecode(encoded, cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)


def run_inprocess(world: World, folder: Path, policy_file: Optional[Path], seed: int, time_limit: float,
                  wall_limit: float = math.inf, sim_params: Optional[Path] = None,
                  navigator_params: Optional[Path] = None, navigator_map: bool = False,
                  profile: str = "gazebo", prebuilt_map: bool = False, until_found: bool = False) -> InProcessMission:
    """One mission in this process, as mission.launch would run it (``profile`` gazebo or tb3_real, as its
    ``profile:=``; tb3_real starts the explorer's own localiser at the spawn, as the evaluation's ROS engine
    does), or as mission_map.launch with ``prebuilt_map`` (the world's map for the navigator and the
    explorer's grid); writes ``report.json`` (+ PNG and map) and ``stats.json`` into ``folder``, as the nodes
    do. ``until_found``: ended once every object is found (see :meth:`InProcessMission.run`). Returns the mission."""
    folder.mkdir(parents=True, exist_ok=True)
    profile_params = CONFIG_DIR / ("sim_tb3_real.yaml" if profile == "tb3_real" else "sim.yaml")
    sim_values = load_values(SIM_PARAMS, sim_params or profile_params, world=str(world.source),
                             seed=seed, speed=0.0, time_limit=time_limit, sync_topics=[])
    spawn = world.robot_pose
    real = {"camera_transport": "compressed", "initial_pose_x": spawn.x, "initial_pose_y": spawn.y,
            "initial_pose_a": spawn.yaw} if profile == "tb3_real" else {}
    explorer_values = load_values(EXPLORER_PARAMS, CONFIG_DIR / "explorer.yaml", policy_file,
                                  time_limit=time_limit, keepout_margin=0.0, report_path=str(folder / "report.json"),
                                  **real)
    navigator_values = load_values(NAV_PARAMS, CONFIG_DIR / "navigator.yaml", navigator_params, fault_seed=seed)
    prebuilt = rasterize_world(world, 0.05) if navigator_map or prebuilt_map else None
    mission = InProcessMission(world, sim_values, explorer_values, navigator_values, prebuilt,
                               prebuilt if prebuilt_map else None)
    mission.run(time_limit, wall_limit, until_found)
    mission.mission.write_report(folder / "report.json", mission.clock)
    stats = {**mission.sim.stats(with_coverage=True), "errors": {"count": 0, "last": None},
             "localisation_error": mission.frames.error_stats()}
    write_atomic(folder / "stats.json", json.dumps(stats, indent=2) + "\n")
    return mission


def main(argv: Optional[List[str]] = None) -> int:
    """One in-process mission from the command line (what ``evaluate --engine inprocess`` runs per mission)."""
    parser = argparse.ArgumentParser(prog="python3 -m minitask5.evaluation.inprocess",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("--world", required=True, help="world name or path")
    parser.add_argument("--folder", required=True, help="where report.json and stats.json go")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--time-limit", type=float, default=600.0, help="sim seconds")
    parser.add_argument("--policy-file", default="", help="explorer parameters on top of config/explorer.yaml")
    parser.add_argument("--sim-params", default="", help="simulator parameter file (default config/sim.yaml)")
    parser.add_argument("--navigator-params", default="", help="navigator parameters on top of config/navigator.yaml")
    parser.add_argument("--navigator-map", action="store_true", help="the navigator plans on the world's map")
    parser.add_argument("--profile", choices=("gazebo", "tb3_real"), default="gazebo",
                        help="robot profile, as mission.launch's profile:=")
    parser.add_argument("--prebuilt-map", action="store_true",
                        help="as mission_map.launch: the navigator and the explorer start from the world's map")
    parser.add_argument("--until-found", action="store_true",
                        help="end the mission once every object is found (finished all_found)")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s", stream=sys.stdout)
    try:
        world = open_world(args.world)
    except WorldError as err:
        print(f"inprocess: {err}", file=sys.stderr)
        return 2
    run_inprocess(world, Path(args.folder), Path(args.policy_file) if args.policy_file else None, args.seed,
                  args.time_limit, sim_params=Path(args.sim_params) if args.sim_params else None,
                  navigator_params=Path(args.navigator_params) if args.navigator_params else None,
                  navigator_map=args.navigator_map, profile=args.profile,
                  prebuilt_map=args.prebuilt_map, until_found=args.until_found)
    return 0


if __name__ == "__main__":
    sys.exit(main())
