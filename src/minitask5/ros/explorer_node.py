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
from pathlib import Path
from typing import Optional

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

from minitask5.driven import driven_mask, grown_keepout
from minitask5.explorer.behaviours import Command
from minitask5.explorer.mission import (CycleInput, ImageInput, Mission, Names, PlacedScan, ScanInput, found_text,
                                        summary_lines)
from minitask5.explorer.report import default_report_path
from minitask5.explorer.settings import EXPLORER_PARAMS
from minitask5.guard import CycleGuard, InjectedErrors
from minitask5.logs import ThrottledLog
from minitask5.params import ParamError, read_params
from minitask5.perception.camera_model import CameraPose, Intrinsics
from minitask5.perception.objects import TrackedObject
from minitask5.ros.conversions import (cloud_xyz, occupancy_grid_problem, occupancy_grid_to_grid,
                                       occupancy_msg, private_names, store_latest)
from minitask5.ros.goal_client import MoveBaseGoals
from minitask5.ros.heartbeat import Heartbeat
from minitask5.ros.images import compressed_to_rgb, raw_to_rgb
from minitask5.ros.localisation import MapFrame
from minitask5.ros.markers import object_markers, target_markers
from minitask5.ros.reconfigure import serve_live_params
from minitask5.ros.scans import LatestGoodScan
from minitask5.ros.subscriptions import WatchedSubscriber, WatchedSubscribers
from minitask5.ros.tf_utils import quaternion_of
from minitask5.scan import ScanPoints

STATES = {GoalStatus.PENDING: "active", GoalStatus.ACTIVE: "active", GoalStatus.SUCCEEDED: "succeeded",
          GoalStatus.ABORTED: "aborted", GoalStatus.REJECTED: "aborted", GoalStatus.PREEMPTED: "idle",
          GoalStatus.RECALLED: "idle", GoalStatus.LOST: "idle"}


class ExplorerNode:
    """Wiring only: messages and transforms into :class:`Mission` cycles, its commands out to move_base and
    cmd_vel, its state out to topics and the report."""

    def __init__(self, p: dict):
        self.p = p
        self.guard = CycleGuard("explorer", rospy.logerr, on_error=self._stop, ending=rospy.is_shutdown)
        self.tf = tf2_ros.Buffer(cache_time=rospy.Duration(30.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf)
        self.map_frame = MapFrame(self.tf, p)
        self.camera_topic = p["camera_topic"] + ("/compressed" if p["camera_transport"] == "compressed" else "")
        log = ThrottledLog(rospy.loginfo, rospy.logwarn, rospy.logerr, rospy.get_time)
        names = Names(scan=rospy.resolve_name("scan"), camera=rospy.resolve_name(self.camera_topic))
        self.mission = Mission(p, log, names, on_found=self._on_found)
        self.model = self.mission.model
        self.report_path = Path(p["report_path"]) if p["report_path"] else default_report_path()
        self._lock = threading.Lock()
        self._live_changes: dict = {}
        self._scan: Optional[LaserScan] = None
        self._image = None  # the latest Image or CompressedImage
        self._info: Optional[CameraInfo] = None
        self._prebuilt: Optional[OccupancyGrid] = None
        self._scan_used = None  # stamp of the latest scan the mission took
        self.scans = LatestGoodScan(p["no_return_zero"])
        self.over = False
        self._goal_active = False
        self._drove = False
        self._last_map_pub = -math.inf
        self._keepout_version = -1
        self._keepout_mask: Optional[np.ndarray] = None  # the tiles as last published on ~keepout
        self._keepout_centres = np.zeros((0, 2))  # their cell centres (m), for ~keepout_cloud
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
        self.mission.paused = True
        return TriggerResponse(True, "paused")

    def _resume(self, _req) -> TriggerResponse:
        self.mission.paused = False
        return TriggerResponse(True, "resumed")

    def _report(self, _req) -> TriggerResponse:
        return TriggerResponse(True, json.dumps(self._write_report()))

    def _on_reconfigure(self, changes: dict) -> None:
        with self._lock:
            self._live_changes.update(changes)

    # ----------------------------------------------------------------- the cycle

    def _cycle(self, _event) -> None:
        now = rospy.Time.now()
        t = now.to_sec()
        self.heartbeat.beat(now)
        self.map_frame.publish(now)
        if self.over:
            return
        self.injected_errors.check(t)
        with self._lock:
            scan, image, info, prebuilt = self._scan, self._image, self._info, self._prebuilt
            self._image, self._prebuilt, changes, self._live_changes = None, None, self._live_changes, {}
        if changes:
            self.mission.reconfigure(changes)
        self.watched_subscribers.check()
        if prebuilt is not None:
            self.guard.working_on = f"the map on {rospy.resolve_name(self.p['prebuilt_map_topic'])}"
            self._seed(prebuilt)
        inp = CycleInput(now=t, pose=self._pose(), frame=self.frame, goal_state=self._goal_state())
        self.scans.update(scan, t)
        inp.scan_problem = self.scans.problem
        if self.scans.scan is not None and self.scans.points is not None:
            scan = self.scans.scan
            inp.scan = ScanInput(self.scans.points, scan.range_max, (now - scan.header.stamp).to_sec())
            if inp.pose is not None and inp.scan.age <= self.p["scan_timeout"]:
                self.guard.working_on = f"the scan on {rospy.resolve_name('scan')} stamped " \
                                        f"{scan.header.stamp.to_sec():.2f}"
                inp.placed = self._place(scan, self.scans.points)
        if image is not None and inp.pose is not None:
            self.guard.working_on = f"the image on {rospy.resolve_name(self.camera_topic)}"
            inp.image = self._image_input(image, info)
        self.guard.working_on = "choosing what to do"
        out = self.mission.step(inp)
        self._apply(out.command)
        if out.behaviour is not None:
            if out.behaviour != self._behaviour_name:
                self._behaviour_name = out.behaviour
                self.behaviour_pub.publish(String(data=out.behaviour))
            self._publish(t)
        if out.finished is not None:
            report = self._write_report()
            rospy.loginfo("\n".join(summary_lines(report) + [
                f"  report: {self.report_path} (map: {self.report_path.with_suffix('.png')})"]))
        if out.over:
            self.over = True
            if out.finished is None:
                self._write_report()  # after the drive back to the start
            if not self.p["keep_alive"]:
                rospy.signal_shutdown(f"mission over: {self.mission.finished}")

    def _stop(self) -> None:
        """After a failed cycle: stop and cancel the goal (the next cycle decides again)."""
        self._apply(Command(drive=(0.0, 0.0), cancel=True))
        self.mission.progress.hold()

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

    def _place(self, scan: LaserScan, classified: ScanPoints) -> Optional[PlacedScan]:
        """A scan not given to the mission yet, placed at its stamp; None if given already or not placeable yet.
        One whose transform has not come yet is tried again next cycle (under load the scan often arrives
        before tf for its stamp)."""
        if self._scan_used == scan.header.stamp:
            return None
        laser_pose, why = self.map_frame.laser_pose(scan.header.frame_id, scan.header.stamp, classified)
        if laser_pose is None:
            rospy.logwarn_throttle(5.0, f"explorer: cannot place the scan: {why}")
            return None
        self._scan_used = scan.header.stamp
        stamp = scan.header.stamp.to_sec()
        grid_scan = self.mission.grid_points(scan.ranges, scan.angle_min, scan.angle_increment, scan.range_min,
                                             scan.range_max, stamp)
        return PlacedScan(laser_pose, classified, grid_scan, stamp)

    def _image_input(self, image, info: Optional[CameraInfo]) -> Optional[ImageInput]:
        """An Image or CompressedImage as pixels, camera model and camera pose (None, with a named error, when it
        does not add up or cannot be placed)."""
        pixels, problem = compressed_to_rgb(image) if isinstance(image, CompressedImage) else raw_to_rgb(image)
        if pixels is None:
            rospy.logerr_throttle(10.0, f"explorer: {rospy.resolve_name(self.camera_topic)}: image dropped: "
                                        f"{problem}")
            return None
        intrinsics = self._intrinsics(info, *pixels.shape[1::-1])
        camera = self._camera_pose(image.header.frame_id, image.header.stamp)
        return None if camera is None else ImageInput(pixels, intrinsics, camera)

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

    def _camera_pose(self, frame: str, stamp) -> Optional[CameraPose]:
        """Where the camera was when the image was taken (the latest pose if tf cannot say yet)."""
        place, why = self.map_frame.camera(frame, stamp)
        if place is None:
            rospy.logwarn_throttle(5.0, f"explorer: cannot place the image: {why}")
            return None
        x, y, z, heading = place
        return CameraPose(x, y, heading, z)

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
        if command.drive is not None and (command.drive != (0.0, 0.0) or self._drove):
            cmd = Twist()
            cmd.linear.x, cmd.angular.z = command.drive
            self.cmd_pub.publish(cmd)
            self._drove = command.drive != (0.0, 0.0)

    # ----------------------------------------------------------------- outputs

    def _on_found(self, obj: TrackedObject) -> None:
        self.found_pub.publish(String(data=found_text(obj)))
        self._publish_objects()
        self._write_report()

    def _grid_msg(self, data: np.ndarray) -> OccupancyGrid:
        return occupancy_msg(data, self.model.grid.geometry, self.frame, rospy.Time.now())

    def _publish(self, t: float) -> None:
        if t - self._last_map_pub >= 1.0:
            self._last_map_pub = t
            self.map_pub.publish(self._grid_msg(self.model.grid.to_int8()))
            self._publish_targets()
            self._refresh_keepout()  # the path has grown: the margin yields along it
            # an obstacle layer keeps only fresh observations: the tile cloud goes out at 1 Hz, changed or not
            self.keepout_cloud_pub.publish(cloud_xyz(self._keepout_centres, self.p["keepout_cloud_height"],
                                                     self.frame, rospy.Time.now()))
        elif self.model.keepout.version != self._keepout_version:
            self._refresh_keepout()

    def _refresh_keepout(self) -> None:
        """The published tiles: the keepout cells grown by ~keepout_margin except along the driven path
        (driven.grown_keepout); ~keepout goes out when they change."""
        keepout, grid = self.model.keepout, self.model.grid
        self._keepout_version = keepout.version
        margin = self.p["keepout_margin"]
        driven = driven_mask(grid.geometry, self.model.path if margin > 0.0 else ())  # the whole path: only if used
        mask = grown_keepout(keepout.mask(), margin, grid.geometry.resolution, driven)
        if self._keepout_mask is not None and self._keepout_mask.shape == mask.shape and \
                np.array_equal(mask, self._keepout_mask):
            return
        self._keepout_mask = mask
        rows, cols = np.nonzero(mask)
        self._keepout_centres = grid.geometry.centers_of(rows, cols).reshape(-1, 2)
        self.keepout_pub.publish(self._grid_msg(np.where(mask, 100, 0).astype(np.int8)))

    def _publish_objects(self) -> None:
        self.objects_pub.publish(object_markers(self.model.found_objects(), self.frame))

    def _publish_targets(self) -> None:
        self.frontiers_pub.publish(target_markers(self.model.last_targets, self.frame))

    def _write_report(self) -> dict:
        """The report (JSON, PNG, map), written atomically, as it stands now."""
        return self.mission.write_report(self.report_path, rospy.get_time(), self.guard.summary())

    def _on_shutdown(self) -> None:
        if self.mission.finished is None and self.mission.started is not None:
            self.mission.finished = "shutdown"
            try:
                self.cmd_pub.publish(Twist())
            except rospy.ROSException:
                pass
        if self.mission.started is not None:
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
