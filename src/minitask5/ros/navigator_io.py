"""The navigator node's scan intake and outputs: each new scan marked on the costmap once, the obstacle and
tile points near the robot for the safety check; ``cmd_vel``, ``~plan``, ``~costmap`` and the action's
feedback. Used by :mod:`minitask5.ros.navigator_node`; poses in ``~global_frame`` (m, rad), points in
``~robot_base_frame``."""
from __future__ import annotations

from typing import Any, Dict, Optional, Tuple

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PoseStamped, Twist
from move_base_msgs.msg import MoveBaseFeedback
from nav_msgs.msg import OccupancyGrid, Path
from sensor_msgs.msg import LaserScan

from minitask5.navigation.costmap import Costmap
from minitask5.navigation.sensing import NearPoints, mark_scan
from minitask5.ros.conversions import occupancy_msg
from minitask5.ros.goal_server import GoalServer
from minitask5.ros.scans import LatestGoodScan
from minitask5.ros.tf_utils import Pose2, lookup_pose2, quaternion_of


class ScanIntake:
    """The newest good scan into the costmap (once, at its stamp) and into the points the safety check uses.
    ``p``: the node's parameters."""

    def __init__(self, costmap: Costmap, tf: tf2_ros.Buffer, p: Dict[str, Any]):
        self.costmap = costmap
        self.tf = tf
        self.p = p
        self.scans = LatestGoodScan(p["no_return_zero"])
        self._scan_used: Optional[rospy.Time] = None
        self._scan_in_base: Optional[Tuple[float, float, float]] = None
        self._near_points = NearPoints()

    def use(self, scan: Optional[LaserScan], now: rospy.Time, pose: Optional[Pose2]
            ) -> Tuple[np.ndarray, float, bool]:
        """Mark the costmap with a new scan; (obstacle and tile points near the robot in its base frame (N, 2)
        m, the clearance the costmap gives there, whether the scan is fresh enough to drive by)."""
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
        points, clearance = self._near_points(classified, self._scan_in_base, self.costmap, pose)
        return points, clearance, fresh


class NavOutputs:
    """``cmd_vel`` (a stop sent once after moving, then silence), ``~plan``, ``~costmap`` (at
    ``~costmap_publish_frequency``, only while someone listens) and the goal's feedback."""

    def __init__(self, costmap: Costmap, server: GoalServer, p: Dict[str, Any]):
        self.costmap = costmap
        self.server = server
        self.p = p
        self.cmd_pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        self.plan_pub = rospy.Publisher("~plan", Path, queue_size=1, latch=True)
        self.costmap_pub = rospy.Publisher("~costmap", OccupancyGrid, queue_size=1, latch=True)
        self._was_moving = False
        self._last_costmap_pub = rospy.Time(0)

    def command(self, v: float, w: float) -> None:
        """Drive at ``v`` m/s, ``w`` rad/s."""
        moving = v != 0.0 or w != 0.0
        if moving or self._was_moving:
            cmd = Twist()
            cmd.linear.x, cmd.angular.z = v, w
            self.cmd_pub.publish(cmd)
        self._was_moving = moving

    def feedback(self, goal_id: Optional[str], pose: Pose2, now: rospy.Time) -> None:
        """The robot's pose as the action's feedback on goal ``goal_id``."""
        feedback = MoveBaseFeedback()
        feedback.base_position.header.stamp = now
        feedback.base_position.header.frame_id = self.p["global_frame"]
        feedback.base_position.pose.position.x, feedback.base_position.pose.position.y = pose[0], pose[1]
        feedback.base_position.pose.orientation = quaternion_of(pose[2])
        self.server.publish_feedback(goal_id, feedback)

    def plan(self, plan: Optional[np.ndarray], now: rospy.Time) -> None:
        """A new plan ((N, 2) m, global frame) on ``~plan``."""
        if plan is None:
            return
        msg = Path()
        msg.header.stamp = now
        msg.header.frame_id = self.p["global_frame"]
        for x, y in plan:
            pose = PoseStamped()
            pose.header = msg.header
            pose.pose.position.x, pose.pose.position.y = float(x), float(y)
            pose.pose.orientation.w = 1.0
            msg.poses.append(pose)
        self.plan_pub.publish(msg)

    def costmap_if_due(self, now: rospy.Time) -> None:
        """``~costmap`` when its period has passed and someone subscribes."""
        rate = self.p["costmap_publish_frequency"]
        geometry = self.costmap.geometry
        if rate <= 0 or geometry is None or (now - self._last_costmap_pub).to_sec() < 1.0 / rate:
            return
        if self.costmap_pub.get_num_connections() == 0:
            return
        self._last_costmap_pub = now
        self.costmap_pub.publish(occupancy_msg(self.costmap.as_occupancy(), geometry, self.p["global_frame"], now))
