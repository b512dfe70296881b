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
