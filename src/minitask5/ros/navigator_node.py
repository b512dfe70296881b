"""Node ``navigator``: a move_base-compatible action server over the navigation core.

Serves ``move_base`` (move_base_msgs/MoveBaseAction) and ``move_base_simple/goal``
(geometry_msgs/PoseStamped). Subscribes ``~map_topic``, ``~keepout_topic`` (OccupancyGrid)
and ``scan``; uses tf ``~global_frame -> ~robot_base_frame``. Publishes ``cmd_vel``,
``~plan`` (nav_msgs/Path), ``~costmap`` (OccupancyGrid) and ``~heartbeat`` (std_msgs/Header,
the sim time of each control cycle). Parameters: :data:`minitask5.navigation.settings.NAV_PARAMS`.

Callbacks only store what arrives; the control timer does the work.
"""
from __future__ import annotations

import math
import sys
import threading
from typing import Optional, Tuple

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PoseStamped, Twist
from move_base_msgs.msg import MoveBaseFeedback, MoveBaseResult
from nav_msgs.msg import OccupancyGrid, Path
from sensor_msgs.msg import LaserScan

from minitask5.gridgeom import GridGeometry
from minitask5.guard import CycleGuard, InjectedErrors
from minitask5.navigation.costmap import Costmap
from minitask5.navigation.navigator import Navigator, Status
from minitask5.navigation.sensing import mark_scan, near_points
from minitask5.navigation.faults import NavFaults
from minitask5.navigation.settings import NAV_PARAMS, nav_fault_config, navigator_config
from minitask5.params import ParamError, read_params
from minitask5.ros.conversions import (occupancy_grid_problem, occupancy_msg, pose_problem,
                                       private_names, store_latest)
from minitask5.ros.goal_server import GoalServer
from minitask5.ros.heartbeat import Heartbeat
from minitask5.ros.scans import LatestGoodScan
from minitask5.ros.subscriptions import WatchedSubscriber, WatchedSubscribers
from minitask5.ros.tf_utils import Pose2, lookup_pose2, pose2_of, quaternion_of
from minitask5.scan import compose


def geometry_of(msg: OccupancyGrid) -> GridGeometry:
    info = msg.info
    return GridGeometry(info.resolution, info.origin.position.x, info.origin.position.y, info.width, info.height)


def grid_data(msg: OccupancyGrid) -> np.ndarray:
    return np.asarray(msg.data, dtype=np.int8).reshape(msg.info.height, msg.info.width)


class NavigatorNode:
    def __init__(self, values: dict):
        self.p = values
        nav_config, costmap_config = navigator_config(values)
        self.costmap = Costmap(costmap_config)
        self.core = Navigator(self.costmap, nav_config, log=rospy.loginfo)
        self.tf = tf2_ros.Buffer(cache_time=rospy.Duration(30.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf)
        self._lock = threading.Lock()
        self._map: Optional[OccupancyGrid] = None
        self._keepout: Optional[OccupancyGrid] = None
        self._scan: Optional[LaserScan] = None
        self._pending_simple: Optional[PoseStamped] = None
        self._active = False
        self._goal_id: Optional[str] = None  # the action goal being driven to; None for a simple goal
        self._was_moving = False
        self._last_costmap_pub = rospy.Time(0)
        self._scan_used: Optional[rospy.Time] = None
        self.scans = LatestGoodScan(values["no_return_zero"])
        self._scan_in_base: Optional[Tuple[float, float, float]] = None
        self.cmd_pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        self.plan_pub = rospy.Publisher("~plan", Path, queue_size=1, latch=True)
        self.costmap_pub = rospy.Publisher("~costmap", OccupancyGrid, queue_size=1, latch=True)
        self.heartbeat = Heartbeat()
        self.watched_subscribers = WatchedSubscribers([
            WatchedSubscriber(values["map_topic"], OccupancyGrid, store_latest(self, self._lock, "_map"),
                              queue_size=1),
            WatchedSubscriber(values["keepout_topic"], OccupancyGrid, store_latest(self, self._lock, "_keepout"),
                              queue_size=1),
            WatchedSubscriber("scan", LaserScan, store_latest(self, self._lock, "_scan"), queue_size=1)])
        rospy.Subscriber("move_base_simple/goal", PoseStamped, self._on_simple_goal, queue_size=1)
        self.server = GoalServer("move_base")
        self.faults = NavFaults(nav_fault_config(values), np.random.default_rng(values["fault_seed"]),
                                exited_before=bool(rospy.get_param("~fault_exited", False)))
        self.exit_code = 0
        self._serving = self._held_back = False
        self._start_server(rospy.Time.now())
        self.guard = CycleGuard("navigator", rospy.logerr, on_error=lambda: self._publish_command(0.0, 0.0),
                                ending=rospy.is_shutdown)
        self.injected_errors = InjectedErrors(values["fault_error_every"])
        self.timer = rospy.Timer(rospy.Duration(1.0 / values["controller_frequency"]),
                                 lambda event: self.guard.run(self._cycle, event))
        self.heartbeat.start()

    def _start_server(self, now: rospy.Time) -> None:
        if self._serving:
            return
        if not self.faults.server_may_start(now.to_sec()):
            self._held_back = self._held_back or not now.is_zero()  # zero: no /clock yet, nothing held back
            return
        if self._held_back:
            rospy.logwarn(f"navigator: injected fault: the move_base action server starts only now, "
                          f"at {now.to_sec():.1f} s")
        self.server.start()
        self._serving = True

    def _inject_faults(self, now: rospy.Time) -> bool:
        """Apply the injected faults due at ``now``; False when the node is to die."""
        t = now.to_sec()
        self._start_server(now)
        if self._active and self.faults.abort_due(t):
            self.core.cancel()
            self._finish(Status.ABORTED, "injected fault: goal aborted on purpose")
        if self.faults.exit_due(t):
            rospy.set_param("~fault_exited", True)
            rospy.logerr(f"navigator: injected fault: exiting at {t:.1f} s")
            self._publish_command(0.0, 0.0)
            self.exit_code = 1
            rospy.signal_shutdown("injected fault")
            return False
        return True

    # ----------------------------------------------------------------- callbacks: store only

    def _on_simple_goal(self, msg: PoseStamped) -> None:
        with self._lock:
            self._pending_simple = msg

    # ----------------------------------------------------------------- the control cycle

    def _cycle(self, event: rospy.timer.TimerEvent) -> None:
        now = rospy.Time.now()
        if not self._inject_faults(now):
            return
        self.heartbeat.beat(now)  # first: a cycle that fails further on has still run
        self.injected_errors.check(now.to_sec())
        self.watched_subscribers.check()
        with self._lock:
            map_msg, self._map = self._map, None
            keepout_msg, self._keepout = self._keepout, None
            scan = self._scan
            simple, self._pending_simple = self._pending_simple, None
        pending = self.server.take_new_goal()
        if map_msg is not None and self._usable_grid(map_msg, self.p["map_topic"]):
            self.guard.working_on = f"the map on {rospy.resolve_name(self.p['map_topic'])}"
            self.costmap.set_static(grid_data(map_msg), geometry_of(map_msg))
        if keepout_msg is not None and self._usable_grid(keepout_msg, self.p["keepout_topic"]):
            self.guard.working_on = f"the keepout grid on {rospy.resolve_name(self.p['keepout_topic'])}"
            self.costmap.set_keepout(grid_data(keepout_msg), geometry_of(keepout_msg))
        self.guard.working_on = "the goal"
        pose, why = lookup_pose2(self.tf, self.p["global_frame"], self.p["robot_base_frame"])
        if simple is not None:
            self.server.set_preempted(self._goal_id, MoveBaseResult(), "replaced by a goal on move_base_simple/goal")
            self._start_goal(simple, now, None)
        if pending is not None:
            self._start_goal(pending[1], now, pending[0])
        if self._active and self.server.cancel_requested(self._goal_id):
            self.core.cancel(now.to_sec())
            self._finish(Status.IDLE, "preempted")
        self.guard.working_on = f"the scan on {rospy.resolve_name('scan')}"
        points, clearance, scan_ok = self._use_scan(scan, now, pose)
        self.guard.working_on = "following the plan"
        if self._active and pose is None:
            rospy.logwarn_throttle(5.0, f"navigator: waiting for the robot's pose: {why}")
        out = self.core.update(now.to_sec(), pose, points, clearance)
        if self._active and not scan_ok:
            out.v, out.w = 0.0, 0.0
            rospy.logwarn_throttle(5.0, f"navigator: no scan newer than {self.p['scan_timeout']} s on "
                                        f"{rospy.resolve_name('scan')}: stopped (never driving blind)")
        if self._active:
            self._publish_command(out.v, out.w)
            if out.new_plan:
                self._publish_plan(now)
            if pose is not None:
                self._feedback(pose, now)
            if out.status in (Status.SUCCEEDED, Status.ABORTED):
                self._finish(out.status, out.message)
        self._maybe_publish_costmap(now)

    @staticmethod
    def _usable_grid(msg: OccupancyGrid, topic: str) -> bool:
        problem = occupancy_grid_problem(msg)
        if problem is not None:
            rospy.logerr_throttle(10.0, f"navigator: {rospy.resolve_name(topic)}: grid ignored: {problem}")
        return problem is None

    def _start_goal(self, target: PoseStamped, now: rospy.Time, goal_id: Optional[str]) -> None:
        self._goal_id = goal_id
        problem = pose_problem(target.pose)
        if problem is not None:
            self._active = True
            self._finish(Status.ABORTED, f"goal refused: {problem}")
            return
        frame = target.header.frame_id or self.p["global_frame"]
        goal = pose2_of(target.pose)
        if frame != self.p["global_frame"]:
            frame_pose, why = lookup_pose2(self.tf, self.p["global_frame"], frame, None, 0.5)
            if frame_pose is None:
                self._active = True
                self._finish(Status.ABORTED, f"cannot use a goal in frame {frame}: {why}")
                return
            goal = compose(frame_pose, goal)
        self.core.set_goal(goal[0], goal[1], goal[2], now.to_sec())
        self._active = True
        robot, _ = lookup_pose2(self.tf, self.p["global_frame"], self.p["robot_base_frame"])
        self.faults.goal_accepted(now.to_sec(), math.hypot(goal[0] - robot[0], goal[1] - robot[1])
                                  if robot is not None else math.inf)
        rospy.loginfo(f"navigator: new goal ({goal[0]:.2f}, {goal[1]:.2f}, {goal[2]:.2f}) in {self.p['global_frame']}")

    def _finish(self, status: Status, message: str) -> None:
        self._publish_command(0.0, 0.0)
        self._active = False
        self.faults.goal_ended()
        if status == Status.ABORTED:
            rospy.logwarn(f"navigator: goal aborted: {message}")
        if not self.server.is_active(self._goal_id):
            return
        if status == Status.SUCCEEDED:
            self.server.set_succeeded(self._goal_id, MoveBaseResult(), message)
        elif status == Status.ABORTED:
            self.server.set_aborted(self._goal_id, MoveBaseResult(), message)
        else:
            self.server.set_preempted(self._goal_id, MoveBaseResult(), message)

    # ----------------------------------------------------------------- scan handling

    def _use_scan(self, scan: Optional[LaserScan], now: rospy.Time, pose: Optional[Pose2]
                  ) -> Tuple[np.ndarray, float, bool]:
        """Mark the costmap with a new scan; obstacle and tile points near the robot (base frame)."""
        empty = np.zeros((0, 2))
        if scan is None:
            return empty, 0.0, False
        self.scans.update(scan, now.to_sec())
        scan, classified, problem = self.scans.scan, self.scans.points, self.scans.problem
        if problem is not None:
            rospy.logerr_throttle(5.0, f"navigator: {rospy.resolve_name('scan')}: unusable scan ({problem}); "
                                       + ("dropped" if scan is not None else "stopped until a good one"))
        if scan is None or classified is None:
            return empty, 0.0, False
        fresh = (now - scan.header.stamp).to_sec() <= self.p["scan_timeout"]
        if self._scan_in_base is None:
            self._scan_in_base, _ = lookup_pose2(self.tf, self.p["robot_base_frame"], scan.header.frame_id)
        if self._scan_in_base is None:
            rospy.logwarn_throttle(5.0, f"navigator: no transform {self.p['robot_base_frame']} -> "
                                        f"{scan.header.frame_id}")
            return empty, 0.0, False
        if self._scan_used != scan.header.stamp:
            self._scan_used = scan.header.stamp
            laser_pose, _ = lookup_pose2(self.tf, self.p["global_frame"], scan.header.frame_id, scan.header.stamp)
            if laser_pose is not None:
                mark_scan(self.costmap, laser_pose, classified, self.p["raytrace_range"])
        points, clearance = near_points(classified, self._scan_in_base, self.costmap, pose)
        return points, clearance, fresh

    # ----------------------------------------------------------------- outputs

    def _publish_command(self, v: float, w: float) -> None:
        moving = v != 0.0 or w != 0.0
        if moving or self._was_moving:
            cmd = Twist()
            cmd.linear.x, cmd.angular.z = v, w
            self.cmd_pub.publish(cmd)
        self._was_moving = moving

    def _feedback(self, pose: Pose2, now: rospy.Time) -> None:
        feedback = MoveBaseFeedback()
        feedback.base_position.header.stamp = now
        feedback.base_position.header.frame_id = self.p["global_frame"]
        feedback.base_position.pose.position.x, feedback.base_position.pose.position.y = pose[0], pose[1]
        feedback.base_position.pose.orientation = quaternion_of(pose[2])
        self.server.publish_feedback(self._goal_id, feedback)

    def _publish_plan(self, now: rospy.Time) -> None:
        goal = self.core.goal
        if goal is None or goal.plan is None:
            return
        msg = Path()
        msg.header.stamp = now
        msg.header.frame_id = self.p["global_frame"]
        for x, y in goal.plan:
            pose = PoseStamped()
            pose.header = msg.header
            pose.pose.position.x, pose.pose.position.y = float(x), float(y)
            pose.pose.orientation.w = 1.0
            msg.poses.append(pose)
        self.plan_pub.publish(msg)

    def _maybe_publish_costmap(self, now: rospy.Time) -> None:
        rate = self.p["costmap_publish_frequency"]
        geometry = self.costmap.geometry
        if rate <= 0 or geometry is None or (now - self._last_costmap_pub).to_sec() < 1.0 / rate:
            return
        if self.costmap_pub.get_num_connections() == 0:
            return
        self._last_costmap_pub = now
        msg = occupancy_msg(self.costmap.as_occupancy(), geometry, self.p["global_frame"], now)
        self.costmap_pub.publish(msg)


def main() -> None:
    rospy.init_node("navigator")
    try:
        values = read_params(NAV_PARAMS, rospy.get_param, source=rospy.get_name(),
                             present=private_names(), extra=("fault_exited",))
    except ParamError as err:
        rospy.logfatal(f"navigator: {err}")
        sys.exit(1)
    node = NavigatorNode(values)
    rospy.loginfo(f"navigator: serving move_base; planning on {values['map_topic']}, keepout from "
                  f"{values['keepout_topic']}, frames {values['global_frame']} -> {values['robot_base_frame']}")
    rospy.spin()
    sys.exit(node.exit_code)
