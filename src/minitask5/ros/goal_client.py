"""A move_base client that holds one goal at a time and is polled, not called back.

actionlib's SimpleActionClient logs "Got a transition callback on a goal handle that we're not
tracking" at ERROR level whenever a status update for a goal it has just replaced is being handled
while the next goal is sent: a race between its callback thread and ``send_goal``, harmless, but an
ERROR line in every mission that replaces goals. The explorer decides on a timer anyway, so it reads
the goal's status there; without a callback there is no race.
"""
from __future__ import annotations

from typing import Optional

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal

# While a cancel is on its way the goal is still pending or running, as SimpleActionClient reports it.
_SETTLED = {GoalStatus.PREEMPTING: GoalStatus.ACTIVE, GoalStatus.RECALLING: GoalStatus.PENDING}


class _ServerOnlyClient(actionlib.ActionClient):
    """An ActionClient that reads status only from the action server it sends goals to.

    A status message from another publisher (a second server, a stray node) does not list the
    explorer's goal, and actionlib would take the goal for lost (and the server for gone): the explorer
    would send it again and again, and the robot never get anywhere.
    """

    def _status_cb(self, msg) -> None:
        publisher = msg._connection_header.get("callerid", "") if hasattr(msg, "_connection_header") else ""
        if self.pub_goal.impl.has_connection(publisher):
            super()._status_cb(msg)


class MoveBaseGoals:
    """The explorer's one move_base goal: send (cancelling the one before), cancel, and read its status."""

    def __init__(self, action_name: str):
        self._client = _ServerOnlyClient(action_name, MoveBaseAction)
        self._handle: Optional[actionlib.ClientGoalHandle] = None

    def server_ready(self, timeout_s: float = 0.001) -> bool:
        """Whether an action server answers on the action's topics (waits up to ``timeout_s`` s)."""
        return self._client.wait_for_server(rospy.Duration(timeout_s))

    def send(self, goal: MoveBaseGoal) -> None:
        """Send ``goal``; the goal sent before, if any, is no longer followed.

        The old goal is not cancelled: the server preempts it when the new one arrives (as with
        SimpleActionClient); a cancel on its own topic could reach move_base first and stop the robot
        for a moment at every replacement.
        """
        self._handle = self._client.send_goal(goal)

    def cancel(self) -> None:
        """Cancel the current goal, if it is still running, and stop following it."""
        if self._handle is not None and self._handle.get_comm_state() != actionlib.CommState.DONE:
            self._handle.cancel()
        self._handle = None

    def status(self) -> int:
        """The current goal's actionlib_msgs/GoalStatus value; LOST when there is none or the server lost it."""
        if self._handle is None:
            return GoalStatus.LOST
        status = self._handle.get_goal_status()
        return _SETTLED.get(status, status)
