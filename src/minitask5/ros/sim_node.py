"""Node ``sim``: the embedded headless simulator, standing in for Gazebo + turtlebot3_gazebo.

Subscribes ``cmd_vel`` (geometry_msgs/Twist). Publishes ``/clock``, ``scan``, ``odom``,
``camera/rgb/image_raw`` (or only ``camera/rgb/image_raw/compressed`` with ``~camera_transport:
compressed``) + ``camera/rgb/camera_info``, tf (``map -> odom -> base_footprint``
and the waffle's static frames), and for evaluation only ``sim/ground_truth`` and
``sim/stats``. Parameters: see :data:`minitask5.sim.settings.SIM_PARAMS` (docs/ros_api.md).

The node owns the clock: it steps the core in fixed sim-time steps and publishes each
sensor when it is due, pacing itself with :class:`minitask5.sim.pacing.Pacer`.
"""
from __future__ import annotations

import json
import math
import sys
import threading
import time
from typing import Optional, Tuple

import rospy
import tf2_ros
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, CompressedImage, Image, LaserScan
from std_msgs.msg import Header, String
from tf2_msgs.msg import TFMessage

from minitask5.common.files import write_atomic
from minitask5.guard import CycleGuard, InjectedErrors
from minitask5.common.params import ParamError, read_params
from minitask5.ros.connections import connection_counts
from minitask5.ros.conversions import private_names
from minitask5.ros.sim_messages import (camera_info, compressed_image, laser_scan, odometry, raw_image,
                                        static_transforms, transform, yaw_quaternion)
from minitask5.sim import kernels
from minitask5.sim.localiser import LocaliserModel
from minitask5.sim.pacing import Pacer, StartupGate
from minitask5.sim.settings import SIM_PARAMS, NodeSettings, sim_config
from minitask5.sim.simulator import Simulator
from minitask5.world import WorldError, open_world

Pose3 = Tuple[float, float, float]
CLOCK_REPEAT_WALL_S = 0.05  # while held by a heartbeat, /clock is repeated this often (wall s)
GATE_CHECK_WALL_S = 0.05  # while held at the start, the master is asked who subscribes this often (wall s)
GATE_QUIET_WALL_S = 2.0  # held at the start longer than this (wall s), the simulator says what it waits for


class SimNode:
    """Wires the simulator core to ROS topics; the loop in :meth:`run` owns sim time."""

    def __init__(self, sim: Simulator, settings: NodeSettings):
        self.sim = sim
        self.settings = settings
        self.pacer = Pacer(settings.speed, settings.sync_lag, settings.sync_timeout,
                           settings.sync_startup_timeout)
        self._lock = threading.Lock()
        self._pending_cmd: Optional[Tuple[float, float]] = None
        spawn = sim.world.robot_pose
        mode = settings.localization if settings.localization != "none" else "odometry"
        self.localiser = LocaliserModel(mode, (spawn.x, spawn.y, spawn.yaw), settings.localization_period)
        self.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        self.scan_pub = rospy.Publisher("scan", LaserScan, queue_size=5)
        self.odom_pub = rospy.Publisher("odom", Odometry, queue_size=10)
        if settings.camera_transport == "compressed":
            self.image_pub = rospy.Publisher("camera/rgb/image_raw/compressed", CompressedImage, queue_size=2)
        else:
            self.image_pub = rospy.Publisher("camera/rgb/image_raw", Image, queue_size=2)
        self.info_pub = rospy.Publisher("camera/rgb/camera_info", CameraInfo, queue_size=2)
        self.tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=50)
        self.truth_pub = rospy.Publisher("sim/ground_truth", Odometry, queue_size=10)
        self.stats_pub = rospy.Publisher("sim/stats", String, queue_size=1, latch=True)
        self.static_tf = tf2_ros.StaticTransformBroadcaster()
        self.static_tf.sendTransform(static_transforms())
        self.cmd_sub = rospy.Subscriber("cmd_vel", Twist, self._on_cmd_vel, queue_size=10)
        for topic in settings.sync_topics:
            self.pacer.expect(topic, sim.time, time.monotonic())
            rospy.Subscriber(topic, Header, self._on_heartbeat, callback_args=topic, queue_size=10)
        self.camera_info = camera_info(sim.config.camera)
        self.gate = StartupGate(settings.sync_startup_timeout, open=not settings.sync_topics)
        self._outputs = (self.clock_pub, self.scan_pub, self.odom_pub, self.image_pub, self.info_pub, self.tf_pub,
                         self.static_tf.pub_tf, self.truth_pub)  # whose subscribers the gate waits for
        self._gate_checked = -math.inf
        self._stats_written = False
        self.guard = CycleGuard("sim", rospy.logerr, on_error=lambda: self.sim.command(0.0, 0.0),
                                ending=rospy.is_shutdown)
        self.injected_errors = InjectedErrors(sim.config.faults.error_every)

    # ----------------------------------------------------------------- callbacks: store only

    def _on_cmd_vel(self, msg: Twist) -> None:
        with self._lock:
            self._pending_cmd = (msg.linear.x, msg.angular.z)

    def _on_heartbeat(self, msg: Header, topic: str) -> None:
        with self._lock:
            self.pacer.beat(topic, msg.stamp.to_sec(), time.monotonic())

    # ----------------------------------------------------------------- loop

    def run(self) -> None:
        """Step the world until shutdown or ``~time_limit``; publish each output when due."""
        dt = self.sim.config.physics_dt
        due = {"odom": 0.0, "scan": 0.0, "camera": 0.0, "stats": 0.0}
        periods = {"odom": 1.0 / self.settings.odom_rate, "scan": 1.0 / self.settings.laser_rate,
                   "camera": 1.0 / self.settings.camera_rate if self.settings.camera_rate > 0 else math.inf,
                   "stats": 1.0}
        self._publish_clock()
        while not rospy.is_shutdown():
            if self.settings.time_limit > 0 and self.sim.time >= self.settings.time_limit - 1e-9:
                rospy.loginfo(f"sim: time limit {self.settings.time_limit} s reached")
                break
            self._wait_until_due(self.sim.time + dt)
            self.guard.run(self._step, due, periods)
        self.write_stats()

    def _step(self, due: dict, periods: dict) -> None:
        """One physics step, then every output that is due (guarded: a failure stops the robot, not the loop)."""
        with self._lock:
            pending, self._pending_cmd = self._pending_cmd, None
        if pending is not None:
            self.sim.command(*pending)
        self.sim.step()
        self._publish_clock()
        self.injected_errors.check(self.sim.time)
        now = self.sim.time + 1e-9
        for name, handler in (("odom", self._publish_odometry), ("scan", self._publish_scan),
                              ("camera", self._publish_camera), ("stats", self._publish_stats)):
            if now >= due[name]:
                due[name] += periods[name] * max(1, math.floor((now - due[name]) / periods[name]) + 1)
                self.guard.working_on = f"publishing {name}"
                handler()

    def _wait_until_due(self, sim_time: float) -> None:
        wait = self.pacer.realtime_wait(sim_time, time.monotonic())
        if wait > 0:
            time.sleep(wait)
        waited = False
        last_clock = time.monotonic()
        while not rospy.is_shutdown():
            with self._lock:
                blocked = bool(self.pacer.blocking(sim_time, time.monotonic()))
            if not blocked and not self._held_at_start():
                break
            waited = True
            if time.monotonic() - last_clock > CLOCK_REPEAT_WALL_S:
                self._publish_clock()  # as a paused Gazebo does: late subscribers still learn the time
                last_clock = time.monotonic()
            time.sleep(0.0005)
        if waited:
            self.pacer.wall_start = None  # re-anchor real-time pacing after waiting for a node

    def _held_at_start(self) -> bool:
        """Whether the startup gate still holds sim time (asking the master at most every GATE_CHECK_WALL_S)."""
        if self.gate.open:
            return False
        now = time.monotonic()
        if now - self._gate_checked < GATE_CHECK_WALL_S:
            return True
        self._gate_checked = now
        with self._lock:
            all_heard = self.pacer.all_heard()
        if self.gate.holds(all_heard, connection_counts(self._outputs, [self.cmd_sub]), now):
            if now - self.gate.wall_start > GATE_QUIET_WALL_S:
                rospy.loginfo_throttle(5.0, "sim: sim time held at its start until connected: "
                                       + (", ".join(self.gate.waiting_for) or "the heartbeats"))
            return True
        if self.gate.timed_out:
            rospy.logwarn(f"sim: starting after {self.gate.timeout:.0f} s (wall) though "
                          + (", ".join(self.gate.waiting_for) or "a synced node") + " is not connected yet")
        else:
            rospy.loginfo(f"sim: every subscriber connected after {now - self.gate.wall_start:.1f} s (wall); "
                          "sim time starts")
        return False

    # ----------------------------------------------------------------- publishers

    def _stamp(self) -> rospy.Time:
        return rospy.Time.from_sec(self.sim.time)

    def _publish_clock(self) -> None:
        self.clock_pub.publish(Clock(clock=self._stamp()))

    def _map_to_odom(self) -> Pose3:
        return self.localiser.map_to_odom(self.sim.time, self.sim.map_to_odom())

    def _publish_odometry(self) -> None:
        stamp = self._stamp()
        odom, body = self.sim.odom, self.sim.body
        self.odom_pub.publish(odometry("odom", "base_footprint", (odom.x, odom.y, odom.yaw), (odom.v, odom.w), stamp,
                                       covariance=1e-3))
        transforms = [transform("odom", "base_footprint", (odom.x, odom.y, 0.0), yaw_quaternion(odom.yaw), stamp)]
        if self.settings.localization != "none":
            mx, my, myaw = self._map_to_odom()
            transforms.append(transform("map", "odom", (mx, my, 0.0), yaw_quaternion(myaw), stamp))
        self.tf_pub.publish(TFMessage(transforms))
        self.truth_pub.publish(odometry("map", "base_footprint", (body.x, body.y, body.yaw), (body.v, body.w), stamp))

    def _publish_scan(self) -> None:
        ranges = self.sim.published_scan()
        if ranges is None:
            return  # a dropped scan or a blackout (fault injection)
        self.scan_pub.publish(laser_scan(self.sim.config.laser, ranges, self.settings.laser_rate, self._stamp()))

    def _publish_camera(self) -> None:
        if self.image_pub.get_num_connections() == 0 and self.info_pub.get_num_connections() == 0:
            return  # nobody looks: skip the render, as Gazebo's camera does
        pixels = self.sim.published_image()
        if pixels is None:
            return  # a dropped frame (fault injection)
        stamp = self._stamp()
        msg = compressed_image(pixels, self.settings.camera_jpeg_quality) \
            if self.settings.camera_transport == "compressed" else raw_image(pixels)
        msg.header.stamp = stamp
        msg.header.frame_id = "camera_rgb_optical_frame"
        self.image_pub.publish(msg)
        self.camera_info.header.stamp = stamp
        self.info_pub.publish(self.camera_info)

    def _stats(self) -> dict:
        return {**self.sim.stats(), "errors": self.guard.summary()}

    def _publish_stats(self) -> None:
        self.stats_pub.publish(String(data=json.dumps(self._stats())))

    def write_stats(self) -> None:
        """Publish the final statistics and write them to ``~stats_path`` (once, atomically)."""
        if self._stats_written:
            return
        self._stats_written = True
        stats = self._stats()
        self.stats_pub.publish(String(data=json.dumps(stats)))
        if self.settings.stats_path:
            stats["laser_seen"] = self.sim.coverage.as_dict()  # the file only: large, and read once, by the evaluation
            write_atomic(self.settings.stats_path, json.dumps(stats, indent=2) + "\n")
        rospy.loginfo(f"sim: {stats['sim_time_s']} s simulated, {stats['path_length_m']} m driven, "
                      f"{stats['collisions']} collisions, {stats['tile_entries']} tile entries"
                      + (f"; stats in {self.settings.stats_path}" if self.settings.stats_path else ""))


def main() -> None:
    rospy.init_node("sim")
    try:
        values = read_params(SIM_PARAMS, rospy.get_param, source=rospy.get_name(),
                             present=private_names())
        config, settings = sim_config(values)
        world = open_world(settings.world)
        sim = Simulator(world, config)
    except (ParamError, WorldError, ValueError) as err:
        rospy.logfatal(f"sim: {err}")
        sys.exit(1)
    kernels.warm_up()  # before the clock starts: numba compiles (or loads) them now, not at the first frame
    node = SimNode(sim, settings)
    rospy.on_shutdown(node.write_stats)
    pace = f"{settings.speed}x real time" if settings.speed > 0 else "as fast as the synced nodes allow"
    rospy.loginfo(f"sim: world {world.name} from {world.source}, seed {config.seed}, {pace}, "
                  f"laser {settings.laser_rate} Hz, camera "
                  f"{settings.camera_rate} Hz at {config.camera.width}x{config.camera.height}")
    node.run()
