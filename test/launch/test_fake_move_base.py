"""The scripted fake move_base answers goals as its parameters say."""
import time

import pytest


def client_for(rospy, timeout):
    import actionlib
    from move_base_msgs.msg import MoveBaseAction

    client = actionlib.SimpleActionClient("/move_base", MoveBaseAction)
    return client, client.wait_for_server(rospy.Duration(timeout))


def goal(x):
    from move_base_msgs.msg import MoveBaseGoal

    g = MoveBaseGoal()
    g.target_pose.header.frame_id = "map"
    g.target_pose.pose.position.x = x
    g.target_pose.pose.orientation.w = 1.0
    return g


def test_scripted_outcomes_delay_feedback_and_received_goals(nodes, ros_client):
    from actionlib_msgs.msg import GoalStatus
    from geometry_msgs.msg import PoseStamped

    received = []
    sub = ros_client.Subscriber("/move_base/received", PoseStamped, lambda m: received.append(m.pose.position.x))
    nodes.start("rosrun", "minitask5", "fake_move_base", "__name:=move_base",
                "_script:=[succeeded, aborted, hang]", "_delay:=0.5", "_startup_delay:=2.0")
    try:
        client, up = client_for(ros_client, 1.0)
        assert not up  # absent during its startup delay
        client, up = client_for(ros_client, 30.0)
        assert up
        feedback = []
        started = time.monotonic()
        client.send_goal(goal(1.0), feedback_cb=lambda f: feedback.append(f.base_position.pose.position.x))
        assert client.wait_for_result(ros_client.Duration(10.0))
        assert client.get_state() == GoalStatus.SUCCEEDED and time.monotonic() - started >= 0.5
        assert feedback and feedback[-1] == 1.0
        client.send_goal(goal(2.0))
        assert client.wait_for_result(ros_client.Duration(10.0))
        assert client.get_state() == GoalStatus.ABORTED
        client.send_goal(goal(3.0))
        assert not client.wait_for_result(ros_client.Duration(2.0))  # hangs
        client.cancel_goal()
        assert client.wait_for_result(ros_client.Duration(5.0))
        assert client.get_state() == GoalStatus.PREEMPTED
        deadline = time.monotonic() + 5.0
        while len(received) < 3 and time.monotonic() < deadline:
            time.sleep(0.05)
        assert received == [1.0, 2.0, 3.0]
    finally:
        sub.unregister()


@pytest.mark.parametrize("script, message", [("[crash]", "unknown outcome 'crash'"),
                                             ("[]", "must list at least one outcome")])
def test_bad_script_is_refused(nodes, script, message):
    proc = nodes.start("rosrun", "minitask5", "fake_move_base", f"__name:=fake_bad_{len(script)}",
                       f"_script:={script}")
    proc.wait(30)
    assert proc.returncode == 1 and message in nodes.output(proc)
