#!/usr/bin/python3
"""rostest node: the navigator in the simulator on the training world, with the tiles as keepout.

Five goals in different rooms all SUCCEED with no collision and no tile entry; a goal inside a
wall is ABORTED within the progress timeout; a new goal preempts the one being driven to.
Writes the mean speed along the five goals to ~report_path when set (for docs/benchmarks.md).
"""
import json
import math
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import Odometry
from std_msgs.msg import String

ROOM_GOALS = [(-1.5, 0.5), (-1.4, -2.5), (2.0, -2.0), (5.3, -2.5), (5.3, 3.0), (1.2, 2.2)]


def goal_at(x, y, yaw=0.0):
    goal = MoveBaseGoal()
    goal.target_pose.header.frame_id = "map"
    goal.target_pose.header.stamp = rospy.Time.now()
    goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = x, y
    goal.target_pose.pose.orientation.z, goal.target_pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return goal


def sim_stats():
    return json.loads(rospy.wait_for_message("sim/stats", String, timeout=30.0).data)


class NavigatorInSim(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        assert cls.client.wait_for_server(rospy.Duration(60.0)), "no move_base action server"

    def test_1_goals_in_five_rooms_succeed_without_collision_or_tile_entry(self):
        start = sim_stats()
        started = rospy.Time.now()
        for x, y in ROOM_GOALS:
            self.client.send_goal(goal_at(x, y))
            finished = self.client.wait_for_result(rospy.Duration(120.0))
            self.assertTrue(finished, f"goal ({x}, {y}) not finished in 120 s")
            self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED,
                             f"goal ({x}, {y}): {self.client.get_goal_status_text()}")
        elapsed = (rospy.Time.now() - started).to_sec()
        rospy.sleep(1.5)
        stats = sim_stats()
        self.assertEqual(stats["collisions"], 0, stats["contacts"])
        self.assertEqual(stats["tile_entries"], 0, stats["entries"])
        driven = stats["path_length_m"] - start["path_length_m"]
        report = rospy.get_param("~report_path", "")
        if report:
            with open(report, "w") as handle:
                json.dump({"goals": len(ROOM_GOALS), "sim_seconds": elapsed, "driven_m": driven,
                           "mean_speed_mps": driven / elapsed, "fraction_of_top_speed": driven / elapsed / 0.26},
                          handle)
        self.assertGreater(driven / elapsed, 0.1)

    def test_2_goal_inside_a_wall_aborts_within_the_progress_timeout(self):
        started = rospy.Time.now()
        self.client.send_goal(goal_at(2.199, 4.872))  # centre of the north wall
        self.assertTrue(self.client.wait_for_result(rospy.Duration(60.0)))
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
        self.assertLessEqual((rospy.Time.now() - started).to_sec(), rospy.get_param("/navigator/progress_timeout"))

    def test_3_new_goal_preempts_the_old_one(self):
        first = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        first.wait_for_server(rospy.Duration(10.0))
        first.send_goal(goal_at(5.3, -2.5))
        rospy.sleep(2.0)
        self.client.send_goal(goal_at(1.2, 3.2))
        self.assertTrue(first.wait_for_result(rospy.Duration(10.0)))
        self.assertEqual(first.get_state(), GoalStatus.PREEMPTED)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(120.0)))
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, self.client.get_goal_status_text())
        self.client.send_goal(goal_at(1.2, 2.2))
        rospy.sleep(1.0)
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(10.0)))
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)
        self.assertEqual(sim_stats()["collisions"], 0)

    def test_4_move_base_simple_goal_drives_there(self):
        pub = rospy.Publisher("move_base_simple/goal", PoseStamped, queue_size=1, latch=True)
        target = PoseStamped()
        target.header.frame_id = "map"
        target.pose.position.x, target.pose.position.y = -1.5, 2.5
        target.pose.orientation.w = 1.0
        pub.publish(target)
        deadline = rospy.Time.now() + rospy.Duration(90.0)
        distance = math.inf
        while rospy.Time.now() < deadline and distance > 0.25:
            truth = rospy.wait_for_message("sim/ground_truth", Odometry, timeout=10.0)
            distance = math.hypot(truth.pose.pose.position.x + 1.5, truth.pose.pose.position.y - 2.5)
            rospy.sleep(0.5)
        self.assertLessEqual(distance, 0.25)


if __name__ == "__main__":
    rospy.init_node("nav_goals")
    rostest.rosrun("minitask5", "nav_goals", NavigatorInSim)
