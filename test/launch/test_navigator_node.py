"""The navigator node on its own: it never drives on a blind scan, and drives once the scan is good."""
import itertools
import math
from pathlib import Path

import pytest
from helpers import wait_for

MAP = Path(__file__).resolve().parents[2] / "config" / "maps" / "comp4034_training" / "comp4034_training.yaml"
NAMES = itertools.count()


@pytest.mark.parametrize("blind_range", [math.nan, math.inf, 0.0], ids=["nan", "inf", "zero"])
def test_a_blind_scan_keeps_the_robot_still_until_a_good_scan_comes(blind_range, nodes, ros_client, clean_params):
    from geometry_msgs.msg import Twist
    from sensor_msgs.msg import LaserScan

    clean_params("/use_sim_time", True)
    n = next(NAMES)
    nodes.start("rosrun", "minitask5", "serve_map", str(MAP), f"__name:=map_server_v{n}", f"map:=/map_v{n}")
    nodes.start("rosrun", "minitask5", "sim", f"__name:=sim_v{n}", "_speed:=1.0", "_camera_rate:=0.0")
    navigator = nodes.start("rosrun", "minitask5", "navigator", f"__name:=navigator_v{n}", f"move_base:=/mb_v{n}",
                            f"scan:=/relayed_scan_{n}", f"cmd_vel:=/cmd_v{n}", f"_map_topic:=/map_v{n}",
                            f"_keepout_topic:=/none_v{n}")
    drives = []
    commands = ros_client.Subscriber(f"/cmd_v{n}", Twist, lambda m: drives.append((m.linear.x, m.angular.z)))
    relay = ros_client.Publisher(f"/relayed_scan_{n}", LaserScan, queue_size=1)
    blind = {"on": True}

    def relay_scan(scan):
        if blind["on"]:
            scan.ranges = [blind_range] * len(scan.ranges)
        relay.publish(scan)

    scans = ros_client.Subscriber("/scan", LaserScan, relay_scan)
    try:
        _check_blind_then_good(nodes, navigator, ros_client, n, drives, blind)
    finally:
        for topic in (scans, commands, relay):
            topic.unregister()


def _check_blind_then_good(nodes, navigator, ros_client, n, drives, blind):
    import actionlib
    from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal

    client = actionlib.SimpleActionClient(f"/mb_v{n}", MoveBaseAction)
    assert client.wait_for_server(ros_client.Duration(30)), nodes.output(navigator)[-2000:]
    goal = MoveBaseGoal()
    goal.target_pose.header.frame_id = "map"
    goal.target_pose.header.stamp = ros_client.Time.now()
    goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = -1.5, 3.2  # 1 m from the spawn, in the open
    goal.target_pose.pose.orientation.w = 1.0
    client.send_goal(goal)
    assert wait_for(lambda: "unusable scan" in nodes.output(navigator), 30), nodes.output(navigator)[-2000:]
    assert f"/relayed_scan_{n}" in nodes.output(navigator)  # the error names the topic
    # 8 s into the goal without progress it tries a recovery (rotate): still no motion while blind
    assert wait_for(lambda: "recovery" in nodes.output(navigator), 30), nodes.output(navigator)[-2000:]
    assert all(d == (0.0, 0.0) for d in drives), drives[:20]
    assert navigator.poll() is None
    blind["on"] = False
    assert wait_for(lambda: any(d != (0.0, 0.0) for d in drives), 30), nodes.output(navigator)[-2000:]
    client.cancel_all_goals()


def test_goals_are_taken_in_the_order_they_arrive_and_a_malformed_one_leaves_the_active_goal_alone(
        nodes, ros_client, clean_params):
    """With actionlib's SimpleActionServer one goal stamped far ahead (a client on wall time under sim time)
    made every later goal 'older' and cancelled on arrival: the robot never drove again."""
    import actionlib
    from actionlib_msgs.msg import GoalStatus
    from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal

    clean_params("/use_sim_time", True)
    n = next(NAMES)
    nodes.start("rosrun", "minitask5", "serve_map", str(MAP), f"__name:=map_server_g{n}", f"map:=/map_g{n}")
    nodes.start("rosrun", "minitask5", "sim", f"__name:=sim_g{n}", "_speed:=1.0", "_camera_rate:=0.0")
    navigator = nodes.start("rosrun", "minitask5", "navigator", f"__name:=navigator_g{n}", f"move_base:=/mb_g{n}",
                            f"_map_topic:=/map_g{n}", f"_keepout_topic:=/none_g{n}")
    client = actionlib.ActionClient(f"/mb_g{n}", MoveBaseAction)
    assert client.wait_for_server(ros_client.Duration(30)), nodes.output(navigator)[-2000:]

    def goal(x, y, stamp, w=1.0):
        g = MoveBaseGoal()
        g.target_pose.header.frame_id, g.target_pose.header.stamp = "map", stamp
        g.target_pose.pose.position.x, g.target_pose.pose.position.y = x, y
        g.target_pose.pose.orientation.w = w
        return client.send_goal(g)

    ahead = goal(-1.5, 3.2, ros_client.Time.from_sec(2e9))  # stamped decades ahead
    assert wait_for(lambda: ahead.get_goal_status() == GoalStatus.ACTIVE, 20)
    later = goal(-1.5, 3.4, ros_client.Time(1))  # stamped long before it: it still replaces it
    assert wait_for(lambda: later.get_goal_status() == GoalStatus.ACTIVE, 20), later.get_goal_status()
    assert wait_for(lambda: ahead.get_goal_status() == GoalStatus.PREEMPTED, 5)
    broken = goal(float("nan"), 3.0, ros_client.Time(2), w=0.0)
    assert wait_for(lambda: broken.get_goal_status() == GoalStatus.REJECTED, 20), broken.get_goal_status()
    assert later.get_goal_status() == GoalStatus.ACTIVE  # the malformed goal disturbed nothing
    assert wait_for(lambda: later.get_goal_status() == GoalStatus.SUCCEEDED, 60), nodes.output(navigator)[-2000:]
