"""The explorer's arbiter as running nodes: the simulator in a small room, a scripted move_base whose
goals hang (never finish, so only the explorer's own decisions change anything), and the explorer.

Scenario worlds are in test/data/worlds/room_*.yaml. What the explorer does is read from its
latched ``~behaviour`` topic, ``cmd_vel`` and the move_base action's status.
"""
import itertools
import threading
import time
from pathlib import Path

from helpers import Recorder, wait_for

WORLDS = Path(__file__).resolve().parents[1] / "data" / "worlds"
NAMES = itertools.count()


def start_room(nodes, world, n, report, camera_topic="camera/rgb/image_raw"):
    nodes.start("rosrun", "minitask5", "sim", f"__name:=sim_a{n}", f"_world:={WORLDS / world}", "_speed:=1.0",
                "_camera_width:=320", "_camera_height:=240")
    nodes.start("rosrun", "minitask5", "fake_move_base", "__name:=move_base", "_script:=[hang]")
    return nodes.start("rosrun", "minitask5", "explorer", f"__name:=explorer_a{n}", f"_camera_topic:={camera_topic}",
                       f"_report_path:={report}")


def test_an_obstacle_ahead_beats_a_red_object_in_view(nodes, ros_client, clean_params, tmp_path):
    from geometry_msgs.msg import Twist
    from std_msgs.msg import String

    clean_params("/use_sim_time", True)
    n = next(NAMES)
    behaviours = Recorder(ros_client, f"/explorer_a{n}/behaviour", String, lambda m: (time.monotonic(), m.data))
    commands = Recorder(ros_client, "/cmd_vel", Twist, lambda m: (time.monotonic(), m.linear.x, m.angular.z))
    explorer = start_room(nodes, "room_box_ahead.yaml", n, tmp_path / "report.json")
    assert wait_for(lambda: behaviours.snapshot(), 60), nodes.output(explorer)[-2000:]
    assert behaviours.snapshot()[0][1] == "avoid obstacle"  # the crate, before the hydrant or exploring
    assert wait_for(lambda: len(behaviours.snapshot()) > 1, 60), nodes.output(explorer)[-2000:]  # it got clear
    cleared_at = behaviours.snapshot()[1][0]
    while_blocked = [(v, w) for t, v, w in commands.snapshot() if t < cleared_at]
    assert while_blocked and all(v <= 0.0 for v, _ in while_blocked)  # never forward toward the crate
    assert any(w != 0.0 for _, w in while_blocked)  # it turned away
    behaviours.close()
    commands.close()


def test_a_tile_ahead_preempts_the_active_move_base_goal(nodes, ros_client, clean_params, tmp_path):
    """The tile appears while move_base drives the robot toward it (the fake move_base hangs: the test drives
    forward on /cmd_vel in its stead; a tile ahead of a robot only turning on the spot does not trigger)."""
    from actionlib_msgs.msg import GoalStatus, GoalStatusArray
    from geometry_msgs.msg import PoseStamped, Twist
    from sensor_msgs.msg import Image
    from std_msgs.msg import String

    clean_params("/use_sim_time", True)
    n = next(NAMES)
    behaviours = Recorder(ros_client, f"/explorer_a{n}/behaviour", String, lambda m: m.data)
    goals = Recorder(ros_client, "/move_base/received", PoseStamped)
    statuses = Recorder(ros_client, "/move_base/status", GoalStatusArray,
                        lambda m: [s.status for s in m.status_list])
    # the explorer's camera is a relay the test opens only once a goal is active: the tile "appears"
    relay = ros_client.Publisher(f"/gate_{n}/image", Image, queue_size=2)
    gate_open = threading.Event()
    ros_client.Subscriber("/camera/rgb/image_raw", Image, lambda msg: gate_open.is_set() and relay.publish(msg),
                          queue_size=2)
    explorer = start_room(nodes, "room_tile_ahead.yaml", n, tmp_path / "report.json", camera_topic=f"/gate_{n}/image")
    assert wait_for(lambda: goals.snapshot(), 60), nodes.output(explorer)[-2000:]
    assert wait_for(lambda: any(GoalStatus.ACTIVE in s for s in statuses.snapshot()), 20)
    # after the start's look round, if any (~behaviour comes from the explorer, the status from move_base: either
    # may arrive first)
    assert wait_for(lambda: behaviours.snapshot()[-1:] == ["explore"], 10), behaviours.snapshot()
    assert "avoid blue tile" not in behaviours.snapshot()
    gate_open.set()
    drive = ros_client.Publisher("/cmd_vel", Twist, queue_size=2)
    forward = Twist()
    forward.linear.x = 0.05

    def driving_until_the_tile_takes_over():
        drive.publish(forward)
        time.sleep(0.1)
        return "avoid blue tile" in behaviours.snapshot()

    assert wait_for(driving_until_the_tile_takes_over, 30), nodes.output(explorer)[-2000:]
    assert wait_for(lambda: any(GoalStatus.PREEMPTED in s for s in statuses.snapshot()), 20), \
        "the explorer did not cancel its move_base goal when the tile took over"
    behaviours.close()
    goals.close()
    statuses.close()


def test_a_found_object_is_not_approached_again(nodes, ros_client, clean_params, tmp_path):
    from std_msgs.msg import String

    clean_params("/use_sim_time", True)
    n = next(NAMES)
    behaviours = Recorder(ros_client, f"/explorer_a{n}/behaviour", String, lambda m: m.data)
    found = Recorder(ros_client, f"/explorer_a{n}/found", String, lambda m: m.data)
    explorer = start_room(nodes, "room_red_ahead.yaml", n, tmp_path / "report.json")
    assert wait_for(lambda: found.snapshot(), 90), nodes.output(explorer)[-3000:]
    assert found.snapshot()[0].startswith("Found red object 1 at (")
    from visualization_msgs.msg import MarkerArray

    marked = ros_client.wait_for_message(f"/explorer_a{n}/objects", MarkerArray, timeout=10)  # latched
    assert [m.text for m in marked.markers if m.ns == "objects"] == ["red 1", "red 1"]  # cylinder and label
    seen_at_find = len(behaviours.snapshot())
    assert "red object" in behaviours.snapshot()
    # the hydrant stays in view (the goal hangs, nothing moves the robot away): no second approach
    time.sleep(15)
    assert "red object" not in behaviours.snapshot()[seen_at_find:], behaviours.snapshot()
    assert len(found.snapshot()) == 1
    behaviours.close()
    found.close()


def test_without_camera_info_the_field_of_view_parameter_is_used_and_objects_are_still_found(
        nodes, ros_client, clean_params, tmp_path):
    from std_msgs.msg import String

    clean_params("/use_sim_time", True)
    n = next(NAMES)
    found = Recorder(ros_client, f"/explorer_a{n}/found", String, lambda m: m.data)
    nodes.start("rosrun", "minitask5", "sim", f"__name:=sim_a{n}", f"_world:={WORLDS / 'room_red_ahead.yaml'}",
                "_speed:=1.0", "_camera_width:=320", "_camera_height:=240")
    nodes.start("rosrun", "minitask5", "fake_move_base", "__name:=move_base", "_script:=[hang]")
    explorer = nodes.start("rosrun", "minitask5", "explorer", f"__name:=explorer_a{n}",
                           f"_camera_info_topic:=/no_camera_info_{n}", f"_report_path:={tmp_path / 'r.json'}")
    assert wait_for(lambda: found.snapshot(), 60), nodes.output(explorer)[-2000:]
    assert found.snapshot()[0].startswith("Found red object 1")
    assert f"no CameraInfo on /no_camera_info_{n}; assuming a 1.085 rad field of view (~camera_fov)" in \
        nodes.output(explorer)
    found.close()
