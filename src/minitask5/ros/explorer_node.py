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
import sys
import threading
from pathlib import Path
from typing import Optional, Tuple

import rospy
import tf2_ros
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import CameraInfo, CompressedImage, Image, LaserScan
from std_srvs.srv import Trigger, TriggerResponse

from minitask5.explorer.behaviours import Command
from minitask5.explorer.mission import CycleInput, CycleOutput, Mission, Names, ScanInput, summary_lines
from minitask5.explorer.report import default_report_path
from minitask5.explorer.settings import EXPLORER_PARAMS
from minitask5.guard import CycleGuard, InjectedErrors
from minitask5.logs import ThrottledLog
from minitask5.common import gridgraph
from minitask5.mapping import coverage
from minitask5.common.params import ParamError, read_params
from minitask5.perception.objects import TrackedObject
from minitask5.ros.conversions import private_names, store_latest
from minitask5.ros.explorer_inputs import CycleInputs
from minitask5.ros.explorer_outputs import Commands, StateTopics
from minitask5.ros.heartbeat import Heartbeat
from minitask5.ros.localisation import MapFrame
from minitask5.ros.reconfigure import serve_live_params
from minitask5.ros.scans import LatestGoodScan
from minitask5.ros.subscriptions import WatchedSubscriber, WatchedSubscribers


class ExplorerNode:
    """Wiring only: messages and transforms into :class:`Mission` cycles (ros/explorer_inputs.py), its commands
    out to move_base and cmd_vel and its state out to topics (ros/explorer_outputs.py) and the report."""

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
        self.inputs = CycleInputs(self.mission, self.map_frame, p, self.camera_topic)
        self.scans = LatestGoodScan(p["no_return_zero"])
        self.over = False
        self.commands = Commands(p["move_base_action"], lambda: self.frame)
        self.topics = StateTopics(self.model, lambda: self.frame, p)
        self.heartbeat = Heartbeat()
        self._subscribe(p)
        rospy.Service("~pause", Trigger, self._pause)
        rospy.Service("~resume", Trigger, self._resume)
        rospy.Service("~report", Trigger, self._report)
        rospy.on_shutdown(self._on_shutdown)
        self.reconfigure_server = serve_live_params(EXPLORER_PARAMS, p, self._on_reconfigure)
        self.injected_errors = InjectedErrors(p["fault_error_every"])
        self.timer = rospy.Timer(rospy.Duration(1.0 / p["rate"]), lambda event: self.guard.run(self._cycle, event))
        self.heartbeat.start()

    def _subscribe(self, p: dict) -> None:
        """Scan, camera (raw or compressed), CameraInfo and the optional prebuilt map: each stores the latest."""
        self._lock = threading.Lock()
        self._live_changes: dict = {}
        self._scan: Optional[LaserScan] = None
        self._image = None  # the latest Image or CompressedImage
        self._info: Optional[CameraInfo] = None
        self._prebuilt: Optional[OccupancyGrid] = None
        self.watched_subscribers = WatchedSubscribers([
            WatchedSubscriber("scan", LaserScan, store_latest(self, self._lock, "_scan"), queue_size=1),
            WatchedSubscriber(self.camera_topic, CompressedImage if p["camera_transport"] == "compressed" else Image,
                              store_latest(self, self._lock, "_image"), queue_size=1, buff_size=2 ** 24),
            WatchedSubscriber(p["camera_info_topic"], CameraInfo, store_latest(self, self._lock, "_info"),
                              queue_size=1)])
        if p["prebuilt_map_topic"]:
            rospy.Subscriber(p["prebuilt_map_topic"], OccupancyGrid, store_latest(self, self._lock, "_prebuilt"),
                             queue_size=1)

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
        try:
            self.map_frame.publish(now)
            if self.over:
                return
            self.injected_errors.check(now.to_sec())
            scan, image, info = self._take_latest()
            inp = self._cycle_input(now, scan, image, info)
            self.guard.working_on = "choosing what to do"
            self._act(self.mission.step(inp), now.to_sec())
        finally:  # last, once the cycle's commands are out: a synced sim does not run on while they are made
            self.heartbeat.beat(now)

    def _take_latest(self) -> Tuple[Optional[LaserScan], object, Optional[CameraInfo]]:
        """The latest scan, image (taken: each is used once) and CameraInfo; live parameter changes and a
        prebuilt map applied on the way."""
        with self._lock:
            scan, image, info, prebuilt = self._scan, self._image, self._info, self._prebuilt
            self._image, self._prebuilt, changes, self._live_changes = None, None, self._live_changes, {}
        if changes:
            self.mission.reconfigure(changes)
        self.watched_subscribers.check()
        if prebuilt is not None:
            self.guard.working_on = f"the map on {rospy.resolve_name(self.p['prebuilt_map_topic'])}"
            self.inputs.seed(prebuilt)
        return scan, image, info

    def _cycle_input(self, now: rospy.Time, scan: Optional[LaserScan], image, info: Optional[CameraInfo]
                     ) -> CycleInput:
        """The mission's input at ``now``: pose, goal state, the scan (placed once, when fresh) and the image."""
        t = now.to_sec()
        inp = CycleInput(now=t, pose=self.inputs.pose(), frame=self.frame, goal_state=self.commands.goal_state())
        self.scans.update(scan, t)
        inp.scan_problem = self.scans.problem
        if self.scans.scan is not None and self.scans.points is not None:
            scan = self.scans.scan
            inp.scan = ScanInput(self.scans.points, scan.range_max, (now - scan.header.stamp).to_sec())
            if inp.pose is not None and inp.scan.age <= self.p["scan_timeout"]:
                self.guard.working_on = f"the scan on {rospy.resolve_name('scan')} stamped " \
                                        f"{scan.header.stamp.to_sec():.2f}"
                inp.placed = self.inputs.place(scan, self.scans.points)
        if image is not None and inp.pose is not None:
            self.guard.working_on = f"the image on {rospy.resolve_name(self.camera_topic)}"
            inp.image = self.inputs.image(image, info)
        return inp

    def _act(self, out: CycleOutput, t: float) -> None:
        """The cycle's command out, its state published, the report written when the mission ends."""
        self.commands.apply(out.command)
        if out.behaviour is not None:
            self.topics.behaviour(out.behaviour)
            self.topics.publish(t)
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
        self.commands.apply(Command(drive=(0.0, 0.0), cancel=True))
        self.mission.progress.hold()

    # ----------------------------------------------------------------- outputs

    def _on_found(self, obj: TrackedObject) -> None:
        self.topics.found(obj)
        self._write_report()

    def _write_report(self) -> dict:
        """The report (JSON, PNG, map), written atomically, as it stands now."""
        return self.mission.write_report(self.report_path, rospy.get_time(), self.guard.summary())

    def _on_shutdown(self) -> None:
        if self.mission.finished is None and self.mission.started is not None:
            self.mission.finished = "shutdown"
            self.commands.stop()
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
    gridgraph.warm_up()  # numba's kernels (where installed) now, not at the first target and the first image
    coverage.warm_up()
    ExplorerNode(values)
    rospy.spin()
