"""What the explorer node sends out: the mission's commands (move_base goals, cmd_vel) and its state
(``~map``, ``~keepout``, ``~keepout_cloud``, ``~objects``, ``~frontiers``, ``~found``, ``~behaviour``).
Used by :mod:`minitask5.ros.explorer_node`; grids in the explorer's frame, times in ROS time."""
from __future__ import annotations

import math
from typing import Any, Callable, Dict, Optional

import numpy as np
import rospy
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Twist
from move_base_msgs.msg import MoveBaseGoal
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray

from minitask5.driven import driven_mask, grown_keepout
from minitask5.explorer.behaviours import Command
from minitask5.explorer.mission import found_text
from minitask5.explorer.model import WorldModel
from minitask5.perception.objects import TrackedObject
from minitask5.ros.conversions import cloud_xyz, occupancy_msg
from minitask5.ros.goal_client import MoveBaseGoals
from minitask5.ros.markers import object_markers, target_markers
from minitask5.ros.tf_utils import quaternion_of

STATES = {GoalStatus.PENDING: "active", GoalStatus.ACTIVE: "active", GoalStatus.SUCCEEDED: "succeeded",
          GoalStatus.ABORTED: "aborted", GoalStatus.REJECTED: "aborted", GoalStatus.PREEMPTED: "idle",
          GoalStatus.RECALLED: "idle", GoalStatus.LOST: "idle"}
MAP_PERIOD = 1.0  # s between ~map (and ~frontiers, ~keepout_cloud) publications


class Commands:
    """The mission's commands out: one move_base goal at a time (``~move_base_action``) and ``cmd_vel``."""

    def __init__(self, action_name: str, frame: Callable[[], str]):
        self.action_name = action_name
        self.frame = frame
        self.move_base = MoveBaseGoals(action_name)
        self.cmd_pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        self._goal_active = False
        self._drove = False

    def goal_state(self) -> str:
        """The goal's state for the mission: unavailable (no server), idle, active, succeeded or aborted (the
        result once, then idle)."""
        if not self.move_base.server_ready():
            rospy.logwarn_throttle(10.0, f"explorer: no move_base action server at "
                                         f"{rospy.resolve_name(self.action_name)}; waiting")
            return "unavailable"
        if not self._goal_active:
            return "idle"
        state = STATES.get(self.move_base.status(), "idle")
        if state != "active":
            self._goal_active = False
        return state

    def apply(self, command: Command) -> None:
        """Cancel, send a goal (x, y, yaw in :attr:`frame`) and drive (m/s, rad/s) as ``command`` says; a stop
        on cmd_vel only after a drive of its own (not to fight another node's commands)."""
        if command.cancel and self._goal_active:
            self.move_base.cancel()
            self._goal_active = False
        if command.goal is not None:
            goal = MoveBaseGoal()
            goal.target_pose.header.frame_id = self.frame()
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

    def stop(self) -> None:
        """A zero twist on cmd_vel, whatever drove last (at shutdown)."""
        try:
            self.cmd_pub.publish(Twist())
        except rospy.ROSException:
            pass


class StateTopics:
    """The explorer's state on topics: the grid, the tiles (grown by ``~keepout_margin`` m except along the
    driven path), the found objects and the targets as markers, announcements, the active behaviour. ``p``:
    the node's parameters (read when used)."""

    def __init__(self, model: WorldModel, frame: Callable[[], str], p: Dict[str, Any]):
        self.model = model
        self.frame = frame
        self.p = p
        self.map_pub = rospy.Publisher("~map", OccupancyGrid, queue_size=1, latch=True)
        self.keepout_pub = rospy.Publisher("~keepout", OccupancyGrid, queue_size=1, latch=True)
        self.keepout_cloud_pub = rospy.Publisher("~keepout_cloud", PointCloud2, queue_size=1)
        self.objects_pub = rospy.Publisher("~objects", MarkerArray, queue_size=1, latch=True)
        self.frontiers_pub = rospy.Publisher("~frontiers", MarkerArray, queue_size=1)
        self.found_pub = rospy.Publisher("~found", String, queue_size=10)
        self.behaviour_pub = rospy.Publisher("~behaviour", String, queue_size=10, latch=True)
        self._behaviour_name = ""
        self._last_map_pub = -math.inf
        self._keepout_version = -1
        self._keepout_mask: Optional[np.ndarray] = None  # the tiles as last published on ~keepout
        self._keepout_centres = np.zeros((0, 2))  # their cell centres (m), for ~keepout_cloud

    def behaviour(self, name: str) -> None:
        """``~behaviour`` when the active behaviour changes."""
        if name != self._behaviour_name:
            self._behaviour_name = name
            self.behaviour_pub.publish(String(data=name))

    def found(self, obj: TrackedObject) -> None:
        """``~found`` and ``~objects`` for a newly found object."""
        self.found_pub.publish(String(data=found_text(obj)))
        self.objects_pub.publish(object_markers(self.model.found_objects(), self.frame()))

    def publish(self, t: float) -> None:
        """The grid, the targets and the tile cloud every ``MAP_PERIOD`` (``t``, s); the tiles when they change."""
        if t - self._last_map_pub >= MAP_PERIOD:
            self._last_map_pub = t
            self.map_pub.publish(self._grid_msg(self.model.grid.to_int8()))
            self.frontiers_pub.publish(target_markers(self.model.last_targets, self.frame()))
            self._refresh_keepout()  # the path has grown: the margin yields along it
            # an obstacle layer keeps only fresh observations: the tile cloud goes out at 1 Hz, changed or not
            self.keepout_cloud_pub.publish(cloud_xyz(self._keepout_centres, self.p["keepout_cloud_height"],
                                                     self.frame(), rospy.Time.now()))
        elif self.model.keepout.version != self._keepout_version:
            self._refresh_keepout()

    def _grid_msg(self, data: np.ndarray) -> OccupancyGrid:
        return occupancy_msg(data, self.model.grid.geometry, self.frame(), rospy.Time.now())

    def _refresh_keepout(self) -> None:
        """The published tiles: the keepout cells grown by ``~keepout_margin`` except along the driven path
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
