"""Node ``fake_move_base``: a scripted move_base action server that never moves anything.

Answers each goal as ``~script`` says (succeeded, aborted or hang, in turn) after ``~delay``
seconds, can start ``~startup_delay`` seconds late, publishes feedback at the goal pose, and
republishes every goal it accepts on ``~received`` (geometry_msgs/PoseStamped) so that tests
can check what a client sent. For testing move_base clients such as the explorer.
"""
from __future__ import annotations

import sys
import threading
from typing import Optional

import actionlib
import rospy
from geometry_msgs.msg import PoseStamped
from move_base_msgs.msg import MoveBaseAction, MoveBaseFeedback, MoveBaseResult

from minitask5.navigation.fake_server import FAKE_PARAMS, FakeSchedule
from minitask5.common.params import ParamError, read_params
from minitask5.ros.conversions import private_names


class FakeMoveBase:
    def __init__(self, schedule: FakeSchedule, rate: float):
        self.schedule = schedule
        self._lock = threading.Lock()
        self._goal: Optional[PoseStamped] = None
        self._received = 0.0
        self._count = -1
        self.received_pub = rospy.Publisher("~received", PoseStamped, queue_size=10)
        self.server = actionlib.SimpleActionServer("move_base", MoveBaseAction, auto_start=False)
        self.server.register_goal_callback(self._on_goal)
        self.server.start()
        rospy.Timer(rospy.Duration(1.0 / rate), self._cycle)

    def _on_goal(self) -> None:
        goal = self.server.accept_new_goal()
        with self._lock:
            self._goal, self._received = goal.target_pose, rospy.Time.now().to_sec()
            self._count += 1
        self.received_pub.publish(goal.target_pose)

    def _cycle(self, _event) -> None:
        # Under the server's locks (in its order), so that a goal arriving meanwhile cannot be the one
        # preempted or finished here: a cancel of the goal before, read just before the next goal was
        # accepted, preempted the new goal at once.
        with self.server.action_server.lock, self.server.lock:
            with self._lock:
                goal, received, count = self._goal, self._received, self._count
            if goal is None or not self.server.is_active():
                return
            if self.server.is_preempt_requested():
                self.server.set_preempted(MoveBaseResult(), "cancelled")
                return
            feedback = MoveBaseFeedback()
            feedback.base_position = goal
            self.server.publish_feedback(feedback)
            outcome = self.schedule.result_due(count, received, rospy.Time.now().to_sec())
            if outcome == "succeeded":
                self.server.set_succeeded(MoveBaseResult(), "fake_move_base: succeeded as scripted")
            elif outcome == "aborted":
                self.server.set_aborted(MoveBaseResult(), "fake_move_base: aborted as scripted")


def main() -> None:
    rospy.init_node("move_base")
    try:
        values = read_params(FAKE_PARAMS, rospy.get_param, source=rospy.get_name(),
                             present=private_names())
        schedule = FakeSchedule.from_params(values["script"], values["delay"])
    except (ParamError, ValueError) as err:
        rospy.logfatal(f"fake_move_base: {err}")
        sys.exit(1)
    if values["startup_delay"] > 0:
        rospy.loginfo(f"fake_move_base: starting the action server in {values['startup_delay']} s")
        rospy.sleep(values["startup_delay"])
    FakeMoveBase(schedule, values["rate"])
    rospy.loginfo(f"fake_move_base: serving move_base with script {list(schedule.script)}, delay {schedule.delay} s")
    rospy.spin()
