"""Node ``explorer``: the whole search mission, over the explorer core.

Subscribes ``scan``, ``~camera_topic`` (sensor_msgs/Image; with ``~camera_transport: compressed``
``~camera_topic/compressed``, sensor_msgs/CompressedImage) + ``~camera_info_topic``; tf ``~global_frame ->
~robot_base_frame`` (falls back to ``~odom_frame``); client of ``~move_base_action``.
Publishes ``~map`` and ``~keepout`` (OccupancyGrid), ``~objects`` (MarkerArray), ``~found``
(String), ``cmd_vel`` (only while a behaviour drives directly), ``~heartbeat`` (Header).
Services ``~pause``, ``~resume``, ``~report`` (std_srvs/Trigger). Parameters:
:data:`minitask5.explorer.settings.EXPLORER_PARAMS`. Callbacks store; the timer decides.
"""
from __future__ import annotations

import json
import math
import sys
import threading
from dataclasses import replace
from pathlib import Path
from typing import Optional, Tuple

import numpy as np
import rospy
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Twist
from move_base_msgs.msg import MoveBaseGoal
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import CameraInfo, CompressedImage, Image, LaserScan, PointCloud2
from std_msgs.msg import String
from std_srvs.srv import Trigger, TriggerResponse
from visualization_msgs.msg import MarkerArray

from minitask5.explorer.behaviours import Arbiter, Command, Context, default_behaviours
from minitask5.explorer.model import WorldModel
from minitask5.explorer.progress import ProgressWatch
from minitask5.explorer.report import default_report_path, write_report
from minitask5.explorer.settings import EXPLORER_PARAMS, behaviour_config, blob_config, model_config
from minitask5.guard import CycleGuard, InjectedErrors
from minitask5.params import ParamError, read_params
from minitask5.perception.camera_model import CameraPose, Intrinsics
from minitask5.perception.frames import DARK, FRESH, FROZEN, FrameCheck, FrameCheckConfig
from minitask5.perception.objects import TrackedObject
from minitask5.ros.conversions import (cloud_xyz, occupancy_grid_problem, occupancy_grid_to_grid,
                                       occupancy_msg, private_names, store_latest)
from minitask5.ros.goal_client import MoveBaseGoals
from minitask5.ros.heartbeat import Heartbeat
from minitask5.ros.images import compressed_to_rgb, raw_to_rgb
from minitask5.ros.markers import object_markers, target_markers
from minitask5.ros.reconfigure import serve_live_params
from minitask5.ros.scans import LatestGoodScan
from minitask5.ros.subscriptions import WatchedSubscriber, WatchedSubscribers
from minitask5.ros.localisation import MapFrame
from minitask5.ros.tf_utils import quaternion_of
from minitask5.scan import ScanPoints, classify_scan, sectors, zero_means_no_return

CAMERA_PRESENT_FRAMES = 10  # usable images before a camera counts as present (a stray frame does not)
BLIND_REANCHOR_S = 3.0  # s without a usable image after which a repeated picture is taken as seen from here
STATES = {GoalStatus.PENDING: "active", GoalStatus.ACTIVE: "active", GoalStatus.SUCCEEDED: "succeeded",
          GoalStatus.ABORTED: "aborted", GoalStatus.REJECTED: "aborted", GoalStatus.PREEMPTED: "idle",
          GoalStatus.RECALLED: "idle", GoalStatus.LOST: "idle"}


class ExplorerNode:
    def __init__(self, p: dict):
        self.p = p
        self.guard = CycleGuard("explorer", rospy.logerr, on_error=self._hold_still)
        self.model = WorldModel(model_config(p), on_found=self._on_found)
        self.arbiter = Arbiter(default_behaviours(behaviour_config(p), rospy.loginfo))
        self._live_changes: dict = {}
        self.progress = ProgressWatch(p["stuck_timeout"])
        self.report_path = Path(p["report_path"]) if p["report_path"] else default_report_path()
        self.tf = tf2_ros.Buffer(cache_time=rospy.Duration(30.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf)
        self._lock = threading.Lock()
        self._scan: Optional[LaserScan] = None
        self._image = None  # the latest Image or CompressedImage
        self._info: Optional[CameraInfo] = None
        self._scan_used = None
        self.scans = LatestGoodScan(p["no_return_zero"])
        self.frame_check = FrameCheck(FrameCheckConfig(min_brightness=p["camera_min_brightness"]))
        self._image_ok_at: Optional[float] = None  # sim s of the latest usable image (None: none yet)
        self._images_ok = 0  # usable images so far: a camera counts as present after CAMERA_PRESENT_FRAMES
        self.map_frame = MapFrame(self.tf, p)
        self.camera_topic = p["camera_topic"] + ("/compressed" if p["camera_transport"] == "compressed" else "")
        self.started: Optional[float] = None
        self.finished: Optional[str] = None
        self.start_pose = None  # (x, y, yaw) in the global frame when the mission started
        self.returning_since: Optional[float] = None  # sim s when the drive back to the start began
        self.returned_home: Optional[bool] = None
        self.paused = False
        self._goal_active = False
        self._last_map_pub = -math.inf
        self._last_progress = -math.inf
        self._keepout_version = -1
        self._keepout_grown: Tuple = (None, None, None)  # (keepout version, margin), grown mask, its centres
        self._drove = False
        self._pose_now = None
        self.move_base = MoveBaseGoals(p["move_base_action"])
        self.cmd_pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        self.map_pub = rospy.Publisher("~map", OccupancyGrid, queue_size=1, latch=True)
        self.keepout_pub = rospy.Publisher("~keepout", OccupancyGrid, queue_size=1, latch=True)
        self.keepout_cloud_pub = rospy.Publisher("~keepout_cloud", PointCloud2, queue_size=1)
        self.objects_pub = rospy.Publisher("~objects", MarkerArray, queue_size=1, latch=True)
        self.frontiers_pub = rospy.Publisher("~frontiers", MarkerArray, queue_size=1)
        self.found_pub = rospy.Publisher("~found", String, queue_size=10)
        self.behaviour_pub = rospy.Publisher("~behaviour", String, queue_size=10, latch=True)
        self._behaviour_name = ""
        self.heartbeat = Heartbeat()
        self.watched_subscribers = WatchedSubscribers([
            WatchedSubscriber("scan", LaserScan, store_latest(self, self._lock, "_scan"), queue_size=1),
            WatchedSubscriber(self.camera_topic, CompressedImage if p["camera_transport"] == "compressed" else Image,
                              store_latest(self, self._lock, "_image"), queue_size=1, buff_size=2 ** 24),
            WatchedSubscriber(p["camera_info_topic"], CameraInfo, store_latest(self, self._lock, "_info"),
                              queue_size=1)])
        self._prebuilt: Optional[OccupancyGrid] = None
        if p["prebuilt_map_topic"]:
            rospy.Subscriber(p["prebuilt_map_topic"], OccupancyGrid, store_latest(self, self._lock, "_prebuilt"),
                             queue_size=1)
        rospy.Service("~pause", Trigger, self._pause)
        rospy.Service("~resume", Trigger, self._resume)
        rospy.Service("~report", Trigger, self._report)
        rospy.on_shutdown(self._on_shutdown)
        self.reconfigure_server = serve_live_params(EXPLORER_PARAMS, p, self._on_reconfigure)
        self.injected_errors = InjectedErrors(p["fault_error_every"])
        self.timer = rospy.Timer(rospy.Duration(1.0 / p["rate"]), lambda event: self.guard.run(self._cycle, event))
        self.heartbeat.start()

    @property
    def frame(self) -> str:
        """The frame the explorer works and reports in (the global frame, or odom without any localiser)."""
        return self.map_frame.frame

    # ----------------------------------------------------------------- callbacks: store only

    def _pause(self, _req) -> TriggerResponse:
        self.paused = True
        return TriggerResponse(True, "paused")

    def _resume(self, _req) -> TriggerResponse:
        self.paused = False
        return TriggerResponse(True, "resumed")

    def _report(self, _req) -> TriggerResponse:
        return TriggerResponse(True, json.dumps(self._write_report()))

    def _on_reconfigure(self, changes: dict) -> None:
        with self._lock:
            self._live_changes.update(changes)

    def _apply_live_changes(self) -> None:
        """Live parameter changes (dynamic_reconfigure) take effect at the start of a cycle."""
        with self._lock:
            changes, self._live_changes = self._live_changes, {}
        if not changes:
            return
        rospy.loginfo("explorer: parameters changed: " + ", ".join(
            f"{name} {self.p[name]} -> {value}" for name, value in sorted(changes.items())))
        self.p.update(changes)
        self.model.config = replace(self.model.config, blobs=blob_config(self.p),
                                    detection_range=self.p["detection_range"])
        self.arbiter.reconfigure(behaviour_config(self.p))

    # ----------------------------------------------------------------- the cycle

    def _cycle(self, _event) -> None:
        now = rospy.Time.now()
        t = now.to_sec()
        self.heartbeat.beat(now)
        self.map_frame.publish(now)
        if self.finished is not None:
            if self.returning_since is not None:
                self._watch_return(t)
            return
        self.injected_errors.check(t)
        self._apply_live_changes()
        self.watched_subscribers.check()
        with self._lock:
            scan, image, info, prebuilt = self._scan, self._image, self._info, self._prebuilt
            self._image, self._prebuilt = None, None
        if prebuilt is not None:
            self.guard.working_on = f"the map on {rospy.resolve_name(self.p['prebuilt_map_topic'])}"
            self._seed(prebuilt)
        pose = self._pose()
        self._pose_now = pose
        self.scans.update(scan, now.to_sec())
        scan, classified, problem = self.scans.scan, self.scans.points, self.scans.problem
        if problem is not None:
            rospy.logerr_throttle(5.0, f"explorer: {rospy.resolve_name('scan')}: unusable scan ({problem}); "
                                       + ("dropped" if scan is not None else "waiting for a good one"))
        if scan is None and problem is not None:
            self._apply(Command(drive=(0.0, 0.0)))  # never drive blind
            return
        if pose is None or scan is None or classified is None:
            rospy.logwarn_throttle(5.0, "explorer: waiting for " + ("the robot's pose" if pose is None else
                                                                    f"a scan on {rospy.resolve_name('scan')}"))
            return
        age = (now - scan.header.stamp).to_sec()
        if age > self.p["scan_timeout"]:
            rospy.logwarn_throttle(5.0, f"explorer: the latest scan on {rospy.resolve_name('scan')} is {age:.1f} s "
                                        f"old: stopped until a fresh one (never driving blind)")
            self._hold_still()
            return
        if self.started is None:
            self.started, self.start_pose = t, pose
            rospy.loginfo(f"explorer: mission started in frame {self.frame} at ({pose[0]:.2f}, {pose[1]:.2f})")
        self.model.add_pose(pose)
        self.guard.working_on = f"the scan on {rospy.resolve_name('scan')} stamped {scan.header.stamp.to_sec():.2f}"
        self._use_scan(scan, classified)
        if image is not None:
            self.guard.working_on = f"the image on {rospy.resolve_name(self.camera_topic)}"
            self._use_image(image, info, t)
        self.guard.working_on = "choosing what to do"
        if self._camera_blind(t):
            self._hold_still()
            return
        if self.paused:
            self._hold_still()
            return
        ctx = self._context(t, pose, classified, scan)
        command, behaviour = self.arbiter.step(ctx)
        if behaviour.name != self._behaviour_name:
            self._behaviour_name = behaviour.name
            self.behaviour_pub.publish(String(data=behaviour.name))
        self._apply(command)
        self._publish(t)
        self._progress(t, behaviour.name)
        if command.done:
            self._finish(command.done)
        elif self.p["time_limit"] > 0 and t - self.started >= self.p["time_limit"]:
            self._finish("time_limit")
        elif self.progress.stuck(t, self.model.path_length, len(self.model.found_objects())):
            rospy.logwarn(f"explorer: no motion and no find for {self.p['stuck_timeout']:.0f} s")
            self._finish("stuck")

    def _hold_still(self) -> None:
        """Stop, cancel the goal, and do not count the wait toward ``stuck`` (stale laser, blind camera, pause)."""
        self._apply(Command(drive=(0.0, 0.0), cancel=True))
        self.progress.hold()

    def _seed(self, msg: OccupancyGrid) -> None:
        topic = rospy.resolve_name(self.p["prebuilt_map_topic"])
        if msg.header.frame_id.lstrip("/") not in ("", self.frame):
            rospy.logerr(f"explorer: {topic}: map in frame {msg.header.frame_id!r}, not {self.frame!r}: ignored")
            return
        problem = occupancy_grid_problem(msg)
        if problem is not None:
            rospy.logerr(f"explorer: {topic}: map ignored: {problem}")
            return
        self.model.seed_map(occupancy_grid_to_grid(msg))
        self.map_frame.seed(self.model.grid)
        rospy.loginfo(f"explorer: grid seeded from {topic} ({msg.info.width}x{msg.info.height} cells at "
                      f"{msg.info.resolution:.3f} m)")

    def _pose(self):
        """The robot's pose in :attr:`frame`, or None (saying why, throttled) while there is none."""
        if not self.map_frame.ready(rospy.get_time()):
            return None
        pose, why = self.map_frame.pose(self.p["robot_base_frame"])
        if pose is None:
            rospy.logwarn_throttle(5.0, f"explorer: no pose: {why}")
        return pose

    def _use_scan(self, scan: LaserScan, classified: ScanPoints) -> None:
        """Give a scan (once) to the world model, placed at its stamp; one whose transform has not come yet is
        tried again next cycle (under load the scan often arrives before tf for its stamp)."""
        if self._scan_used != scan.header.stamp:
            laser_pose, why = self.map_frame.laser_pose(scan.header.frame_id, scan.header.stamp, classified)
            if laser_pose is None:
                rospy.logwarn_throttle(5.0, f"explorer: cannot place the scan: {why}")
            else:
                self._scan_used = scan.header.stamp
                stamp, grid_scan = scan.header.stamp.to_sec(), None
                if self.p["map_beams"] > 0 and self.model.grid_due(stamp):  # thinned only for the grid
                    grid_scan = classify_scan(scan.ranges, scan.angle_min, scan.angle_increment, scan.range_min,
                                              scan.range_max, beams=self.p["map_beams"],
                                              zero_no_return=zero_means_no_return(scan.ranges,
                                                                                  self.p["no_return_zero"]))
                self.model.add_scan(laser_pose, classified, stamp, grid_scan)

    def _use_image(self, image, info: Optional[CameraInfo], now: float) -> None:
        """Use an Image or CompressedImage (dropped, with a named error, when it does not add up)."""
        pixels, problem = compressed_to_rgb(image) if isinstance(image, CompressedImage) else raw_to_rgb(image)
        if pixels is None:
            rospy.logerr_throttle(10.0, f"explorer: {rospy.resolve_name(self.camera_topic)}: image dropped: "
                                        f"{problem}")
            return
        intrinsics = self._intrinsics(info, *pixels.shape[1::-1])
        camera = self._camera_pose(image.header.frame_id, image.header.stamp)
        if camera is None:
            return
        verdict = self.frame_check.check(pixels, camera)
        if verdict in (FROZEN, DARK):
            rospy.logwarn_throttle(5.0, f"explorer: {rospy.resolve_name(self.camera_topic)}: {verdict} image ignored")
            if self._image_ok_at is not None and now - self._image_ok_at > BLIND_REANCHOR_S:
                self.frame_check.reanchor(camera)  # stopped this long: a plain view must not hold it for ever
            return
        self._image_ok_at = now
        self._images_ok += 1
        if verdict == FRESH:  # a repeat holds nothing new
            self.model.add_image(pixels, intrinsics, camera, now)

    def _intrinsics(self, info: Optional[CameraInfo], width: int, height: int) -> Intrinsics:
        """The camera model from CameraInfo, or from ~camera_fov while there is none or it does not add up."""
        topic = rospy.resolve_name(self.p["camera_info_topic"])
        problem = Intrinsics.problem_with(info.K, info.width, info.height) if info is not None else None
        if info is not None and problem is None:
            return Intrinsics.from_k(info.K, info.width, info.height).scaled_to(width, height)
        if problem is not None:
            rospy.logerr_throttle(30.0, f"explorer: {topic}: CameraInfo ignored: {problem}; assuming a "
                                        f"{self.p['camera_fov']:.3f} rad field of view (~camera_fov)")
        else:
            rospy.logwarn_throttle(30.0, f"explorer: no CameraInfo on {topic}; assuming a "
                                         f"{self.p['camera_fov']:.3f} rad field of view (~camera_fov)")
        return Intrinsics.from_fov(width, height, self.p["camera_fov"])

    def _camera_blind(self, now: float) -> bool:
        """Whether images came once and none usable has come for ~camera_timeout (warned, throttled)."""
        timeout = self.p["camera_timeout"]
        if self._image_ok_at is None or self._images_ok < CAMERA_PRESENT_FRAMES or timeout <= 0 or \
                now - self._image_ok_at <= timeout:
            return False
        rospy.logwarn_throttle(5.0, f"explorer: no usable image on {rospy.resolve_name(self.camera_topic)} "
                                    f"for {now - self._image_ok_at:.1f} s: stopped until one comes (tiles are "
                                    f"seen only by the camera)")
        return True

    def _camera_pose(self, frame: str, stamp) -> Optional[CameraPose]:
        """Where the camera was when the image was taken (the latest pose if tf cannot say yet)."""
        place, why = self.map_frame.camera(frame, stamp)
        if place is None:
            rospy.logwarn_throttle(5.0, f"explorer: cannot place the image: {why}")
            return None
        x, y, z, heading = place
        return CameraPose(x, y, heading, z)

    def _context(self, t: float, pose, classified, scan: LaserScan) -> Context:
        around = sectors(classified.hit_angles, classified.hit_ranges, scan.range_max)
        return Context(
            now=t, pose=pose, front_range=around.front, back_range=around.back, left_space=around.left,
            right_space=around.right,
            tile_ahead=self.model.tile_ahead(pose), tile_side=self.model.tile_side(pose),
            objects=self.model.objects_in_view, goal_state=self._goal_state(),
            targets=lambda blacklist: self.model.targets(pose, blacklist),
            turn_room=lambda angle: self.model.turn_room(pose, angle), path_length=self.model.path_length,
            drive_ok=lambda v, w: self.model.drive_ok(pose, v, w), escape=lambda: self.model.escape_command(pose),
            map_signature=self.model.map_signature, closed_regions=lambda: self.model.closed_regions(pose),
            map_updated_at=self.model.grid_stamp)

    def _goal_state(self) -> str:
        if not self.move_base.server_ready():
            rospy.logwarn_throttle(10.0, f"explorer: no move_base action server at "
                                         f"{rospy.resolve_name(self.p['move_base_action'])}; waiting")
            return "unavailable"
        if not self._goal_active:
            return "idle"
        state = STATES.get(self.move_base.status(), "idle")
        if state != "active":
            self._goal_active = False
        return state

    def _apply(self, command: Command) -> None:
        if command.cancel and self._goal_active:
            self.move_base.cancel()
            self._goal_active = False
        if command.goal is not None:
            goal = MoveBaseGoal()
            goal.target_pose.header.frame_id = self.frame
            goal.target_pose.header.stamp = rospy.Time.now()
            goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = command.goal[0], command.goal[1]
            goal.target_pose.pose.orientation = quaternion_of(command.goal[2])
            self.move_base.send(goal)
            self._goal_active = True
        if command.drive is not None and self._pose_now is not None:
            command.drive = self.model.safe_drive(self._pose_now, *command.drive, escaping=command.escaping)
        if command.drive is not None and (command.drive != (0.0, 0.0) or self._drove):
            cmd = Twist()
            cmd.linear.x, cmd.angular.z = command.drive
            self.cmd_pub.publish(cmd)
            self._drove = command.drive != (0.0, 0.0)

    # ----------------------------------------------------------------- outputs

    def _on_found(self, obj: TrackedObject) -> None:
        text = f"Found {obj.cls} object {obj.number} at ({obj.x:.2f}, {obj.y:.2f})"
        rospy.loginfo(f"explorer: {text}")
        self.found_pub.publish(String(data=text))
        self._publish_objects()
        self._write_report()

    def _grid_msg(self, data: np.ndarray) -> OccupancyGrid:
        return occupancy_msg(data, self.model.grid.geometry, self.frame, rospy.Time.now())

    def _publish(self, t: float) -> None:
        if t - self._last_map_pub >= 1.0:
            self._last_map_pub = t
            self.map_pub.publish(self._grid_msg(self.model.grid.to_int8()))
            self._publish_targets()
            # an obstacle layer keeps only fresh observations: the tile cloud goes out at 1 Hz, changed or not
            self.keepout_cloud_pub.publish(cloud_xyz(self._keepout_out()[1], self.p["keepout_cloud_height"],
                                                     self.frame, rospy.Time.now()))
        if self.model.keepout.version != self._keepout_version:
            self._keepout_version = self.model.keepout.version
            self.keepout_pub.publish(self._grid_msg(np.where(self._keepout_out()[0], 100, 0).astype(np.int8)))

    def _keepout_out(self) -> Tuple[np.ndarray, np.ndarray]:
        """The published tiles: the keepout mask grown by ~keepout_margin, and its cell centres (N, 2) m."""
        key = (self.model.keepout.version, self.p["keepout_margin"])
        if self._keepout_grown[0] != key:
            grown = self.model.keepout.grown_mask(self.p["keepout_margin"])
            rows, cols = np.nonzero(grown)
            self._keepout_grown = (key, grown, self.model.grid.geometry.centers_of(rows, cols).reshape(-1, 2))
        return self._keepout_grown[1], self._keepout_grown[2]

    def _publish_objects(self) -> None:
        self.objects_pub.publish(object_markers(self.model.found_objects(), self.frame))

    def _publish_targets(self) -> None:
        self.frontiers_pub.publish(target_markers(self.model.last_targets, self.frame))

    def _progress(self, t: float, behaviour: str) -> None:
        if t - self._last_progress < self.p["progress_log_period"]:
            return
        self._last_progress = t
        found = self.model.found_objects()
        rospy.loginfo(f"explorer: {t - (self.started or t):.0f} s, camera coverage "
                      f"{100 * self.model.camera_coverage():.0f} %, {len(found)} objects found "
                      f"({', '.join(f'{o.cls} {o.number}' for o in found) or 'none'}), active: {behaviour}")

    def _write_report(self, reason: Optional[str] = None) -> dict:
        elapsed = rospy.get_time() - self.started if self.started is not None else 0.0
        explore = self.arbiter.behaviours[-1]
        return write_report(self.model, self.report_path, reason or self.finished, elapsed, self.returned_home,
                            self.guard.summary(), getattr(explore, "unreached", ()))

    def _finish(self, reason: str) -> None:
        self.finished = reason
        self._apply(Command(drive=(0.0, 0.0), cancel=True))
        report = self._write_report(reason)
        lines = [f"explorer: mission over ({reason}) after {report['elapsed_s']:.0f} s, "
                 f"{report['path_length_m']:.1f} m driven, camera coverage {100 * report['camera_coverage']:.0f} %"]
        lines += [f"  {o['class']} object {o['number']} at ({o['x']:.2f}, {o['y']:.2f})" for o in report["objects"]]
        if not report["objects"]:
            lines.append("  no objects found")
        lines += [f"  unreached: {u['kind']} at ({u['x']:.2f}, {u['y']:.2f}), {u['area_m2']:.1f} m^2 ({u['why']})"
                  for u in report["unreached"]]
        lines.append(f"  report: {self.report_path} (map: {self.report_path.with_suffix('.png')})")
        rospy.loginfo("\n".join(lines))
        if self.p["return_home"] and self.start_pose is not None:
            x, y, yaw = self.start_pose
            rospy.loginfo(f"explorer: returning to the start pose ({x:.2f}, {y:.2f})")
            self.returning_since = rospy.get_time()
            self._apply(Command(goal=self.start_pose))
            return
        self._exit(reason)

    def _watch_return(self, t: float) -> None:
        """Follow the goal back to the start pose; then report and exit."""
        pose = self._pose()
        if pose is not None:
            self.model.add_pose(pose)  # the way back counts in the path length
        state = self._goal_state()
        if state in ("active", "unavailable") and t - self.returning_since < self.p["return_timeout"]:
            return
        self.returned_home = state == "succeeded"
        self.returning_since = None
        if self.returned_home:
            rospy.loginfo("explorer: back at the start pose")
        else:
            self._apply(Command(cancel=True))
            rospy.logwarn(f"explorer: could not return to the start pose (move_base: {state}, "
                          f"{t - self.started:.0f} s into the mission)")
        self._write_report()
        self._exit(self.finished or "shutdown")

    def _exit(self, reason: str) -> None:
        if not self.p["keep_alive"]:
            rospy.signal_shutdown(f"mission over: {reason}")

    def _on_shutdown(self) -> None:
        if self.finished is None and self.started is not None:
            self.finished = "shutdown"
            try:
                self.cmd_pub.publish(Twist())
            except rospy.ROSException:
                pass
        if self.started is not None:
            self._write_report()


def main() -> None:
    rospy.init_node("explorer")
    try:
        values = read_params(EXPLORER_PARAMS, rospy.get_param, source=rospy.get_name(),
                             present=private_names())
    except ParamError as err:
        rospy.logfatal(f"explorer: {err}")
        sys.exit(1)
    ExplorerNode(values)
    rospy.spin()
