"""The navigator's move_base action server: one goal at a time, newest arrival first.

actionlib's SimpleActionServer orders goals by their stamps: a goal stamped later than every
other (a client whose clock runs ahead, a wall-time stamp under sim time) becomes "newest" for
good, and every later goal is cancelled on arrival, so the robot never drives again. Here goals
are taken in the order they arrive, a goal that cannot be a planar pose is rejected without
disturbing the one being driven to, and a new goal preempts the current one, as with move_base.

The callbacks only store; the node polls on its timer (``take_new_goal``, ``cancel_requested``)
and ends a goal by its id, so that a goal arriving between a poll and an end is never the one
ended. One lock guards it all: the action server's own, which actionlib holds while it calls
back; taking a second lock inside it, and that lock before it on the timer, deadlocked the
navigator under load.
"""
from __future__ import annotations

from typing import Optional, Tuple

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped
from move_base_msgs.msg import MoveBaseAction

from minitask5.ros.conversions import pose_problem

RUNNING = (GoalStatus.PENDING, GoalStatus.ACTIVE, GoalStatus.PREEMPTING, GoalStatus.RECALLING)


class GoalServer:
    def __init__(self, name: str):
        self._server = actionlib.ActionServer(name, MoveBaseAction, self._goal_cb, self._cancel_cb, auto_start=False)
        self._lock = self._server.lock  # re-entrant; held by actionlib around both callbacks
        self._current: Optional[actionlib.ServerGoalHandle] = None
        self._new: Optional[actionlib.ServerGoalHandle] = None  # accepted, not yet taken by the node
        self._cancelled: Optional[str] = None  # id of the current goal once a cancel for it came

    def start(self) -> None:
        self._server.start()

    def _goal_cb(self, handle: actionlib.ServerGoalHandle) -> None:
        problem = pose_problem(handle.get_goal().target_pose.pose)
        if problem is not None:
            rospy.logwarn_throttle(5.0, f"navigator: goal refused: {problem}")
            handle.set_rejected(None, f"goal refused: {problem}")
            return
        with self._lock:
            previous, self._current, self._new, self._cancelled = self._current, handle, handle, None
            if previous is not None and _running(previous):
                previous.set_canceled(None, "replaced by a newer goal")
            handle.set_accepted("accepted")

    def _cancel_cb(self, handle: actionlib.ServerGoalHandle) -> None:
        with self._lock:
            if self._current is not None and handle.get_goal_id().id == _id(self._current):
                self._cancelled = _id(self._current)

    def take_new_goal(self) -> Optional[Tuple[str, PoseStamped]]:
        """The goal accepted since the last call, as (goal id, target pose), or None."""
        with self._lock:
            handle, self._new = self._new, None
            return None if handle is None else (_id(handle), handle.get_goal().target_pose)

    def cancel_requested(self, goal_id: Optional[str]) -> bool:
        """Whether the client asked to cancel goal ``goal_id`` (still the current one)."""
        with self._lock:
            return goal_id is not None and self._cancelled == goal_id

    def is_active(self, goal_id: Optional[str]) -> bool:
        with self._lock:
            return self._is_current(goal_id)

    def set_succeeded(self, goal_id: Optional[str], result, text: str = "") -> None:
        self._end(goal_id, "set_succeeded", result, text)

    def set_aborted(self, goal_id: Optional[str], result, text: str = "") -> None:
        self._end(goal_id, "set_aborted", result, text)

    def set_preempted(self, goal_id: Optional[str], result, text: str = "") -> None:
        self._end(goal_id, "set_canceled", result, text)

    def publish_feedback(self, goal_id: Optional[str], feedback) -> None:
        with self._lock:
            if self._is_current(goal_id):
                self._current.publish_feedback(feedback)

    def _end(self, goal_id: Optional[str], how: str, result, text: str) -> None:
        with self._lock:
            if self._is_current(goal_id):
                getattr(self._current, how)(result, text)

    def _is_current(self, goal_id: Optional[str]) -> bool:
        return (goal_id is not None and self._current is not None and _id(self._current) == goal_id
                and _running(self._current))


def _id(handle: actionlib.ServerGoalHandle) -> str:
    return handle.get_goal_id().id


def _running(handle: actionlib.ServerGoalHandle) -> bool:
    return handle.get_goal_status().status in RUNNING
