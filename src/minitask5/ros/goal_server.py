"""The navigator's move_base action server: one goal at a time, newest arrival first.

actionlib's SimpleActionServer orders goals by their stamps: a goal stamped later than every
other (a client whose clock runs ahead, a wall-time stamp under sim time) becomes "newest" for
good, and every later goal is cancelled on arrival, so the robot never drives again. Here goals
are taken in the order they arrive, a goal that cannot be a planar pose is rejected without
disturbing the one being driven to, and a new goal preempts the current one, as with move_base.
The node reads the accepted goals and preempt requests on its timer; callbacks only store.
"""
from __future__ import annotations

import threading
from typing import Callable, Optional

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction

from minitask5.ros.conversions import pose_problem

RUNNING = (GoalStatus.PENDING, GoalStatus.ACTIVE, GoalStatus.PREEMPTING, GoalStatus.RECALLING)


class GoalServer:
    def __init__(self, name: str, on_goal: Callable[[object], None], on_preempt: Callable[[], None]):
        self._on_goal, self._on_preempt = on_goal, on_preempt
        self._lock = threading.Lock()
        self._current: Optional[actionlib.ServerGoalHandle] = None
        self._server = actionlib.ActionServer(name, MoveBaseAction, self._goal_cb, self._cancel_cb, auto_start=False)

    def start(self) -> None:
        self._server.start()

    def _goal_cb(self, handle: actionlib.ServerGoalHandle) -> None:
        goal = handle.get_goal()
        problem = pose_problem(goal.target_pose.pose)
        if problem is not None:
            rospy.logwarn_throttle(5.0, f"navigator: goal refused: {problem}")
            handle.set_rejected(None, f"goal refused: {problem}")
            return
        with self._lock:
            previous, self._current = self._current, handle
            if previous is not None and _running(previous):
                previous.set_canceled(None, "replaced by a newer goal")
            handle.set_accepted("accepted")
        self._on_goal(goal.target_pose)

    def _cancel_cb(self, handle: actionlib.ServerGoalHandle) -> None:
        with self._lock:
            if self._current is None or handle.get_goal_id().id != self._current.get_goal_id().id:
                return
        self._on_preempt()

    def is_active(self) -> bool:
        with self._lock:
            return self._current is not None and _running(self._current)

    def _end(self, how: str, result, text: str) -> None:
        with self._lock:
            handle = self._current
            if handle is None or not _running(handle):
                return
            getattr(handle, how)(result, text)

    def set_succeeded(self, result, text: str = "") -> None:
        self._end("set_succeeded", result, text)

    def set_aborted(self, result, text: str = "") -> None:
        self._end("set_aborted", result, text)

    def set_preempted(self, result, text: str = "") -> None:
        self._end("set_canceled", result, text)

    def publish_feedback(self, feedback) -> None:
        with self._lock:
            handle = self._current
            if handle is not None and _running(handle):
                handle.publish_feedback(feedback)


def _running(handle: actionlib.ServerGoalHandle) -> bool:
    return handle.get_goal_status().status in RUNNING
