"""The explorer node against the simulator and a scripted fake move_base: client, services, report."""
import itertools
import json
import re
import signal

import pytest

from helpers import wait_for

NAMES = itertools.count()


def test_explorer_with_an_aborting_move_base_retries_answers_services_and_reports_on_ctrl_c(
        nodes, ros_client, tmp_path, clean_params):
    from std_srvs.srv import Trigger

    clean_params("/use_sim_time", True)  # for the nodes started here; removed afterwards
    report = tmp_path / "report.json"
    n = next(NAMES)
    nodes.start("rosrun", "minitask5", "sim", f"__name:=sim_x{n}", "_speed:=3.0", "_camera_width:=320",
                "_camera_height:=240")
    nodes.start("rosrun", "minitask5", "fake_move_base", "__name:=move_base", "_script:=[aborted]", "_delay:=0.5")
    # Retried without end, so that the mission goes on until Ctrl-C (with 2 retries it ends 'unreachable'); the
    # robot never moves, so without stuck_timeout 0 the mission would end 'stuck' after 120 s of sim time (40 s of
    # wall time at speed 3: a loaded CI machine reached the service call after that).
    explorer = nodes.start("rosrun", "minitask5", "explorer", f"__name:=explorer_x{n}", f"_report_path:={report}",
                           "_progress_log_period:=2.0", "_goal_retries:=1000", "_stuck_timeout:=0.0")
    service = f"/explorer_x{n}/report"
    ros_client.wait_for_service(service, timeout=30)
    from visualization_msgs.msg import MarkerArray

    # The first messages may come before the first target search; some later one must hold targets for RViz.
    seen_targets = []
    subscriber = ros_client.Subscriber(
        f"/explorer_x{n}/frontiers", MarkerArray,
        lambda msg: seen_targets.extend(m for m in msg.markers if m.ns == "targets"))
    assert wait_for(lambda: seen_targets, 60), nodes.output(explorer)[-2000:]
    subscriber.unregister()
    assert wait_for(lambda: "move_base aborted it: tried again in 60 s" in nodes.output(explorer), 60), \
        nodes.output(explorer)[-2000:]
    answer = ros_client.ServiceProxy(service, Trigger)()
    assert answer.success and json.loads(answer.message)["finished"] is None
    assert ros_client.ServiceProxy(f"/explorer_x{n}/pause", Trigger)().message == "paused"
    assert ros_client.ServiceProxy(f"/explorer_x{n}/resume", Trigger)().message == "resumed"
    explorer.send_signal(signal.SIGINT)
    explorer.wait(30)
    written = json.loads(report.read_text())
    assert written["finished"] == "shutdown" and written["elapsed_s"] > 0
    assert (tmp_path / "report.png").exists()


def test_explorer_waits_and_warns_without_a_move_base(nodes, ros_client, tmp_path, clean_params):
    clean_params("/use_sim_time", True)
    n = next(NAMES)
    nodes.start("rosrun", "minitask5", "sim", f"__name:=sim_y{n}", "_speed:=3.0", "_camera_rate:=0.0")
    explorer = nodes.start("rosrun", "minitask5", "explorer", f"__name:=explorer_y{n}",
                           f"_report_path:={tmp_path / 'r.json'}", "_move_base_action:=/nobody_here")
    assert wait_for(lambda: "no move_base action server at /nobody_here" in nodes.output(explorer), 60), \
        nodes.output(explorer)[-2000:]
    assert explorer.poll() is None  # still running, waiting


def test_live_parameters_change_through_dynamic_reconfigure(nodes, ros_client, tmp_path):
    from dynamic_reconfigure.client import Client

    n = next(NAMES)
    name = f"/explorer_z{n}"
    explorer = nodes.start("rosrun", "minitask5", "explorer", f"__name:={name[1:]}",
                           f"_report_path:={tmp_path / 'r.json'}")
    client = Client(name, timeout=30)
    assert client.get_configuration(timeout=10)["green_min_saturation"] == 120
    answer = client.update_configuration({"green_min_saturation": 90, "approach_speed": 0.15,
                                          "stop_distance": 99.0})
    assert answer["green_min_saturation"] == 90
    assert answer["stop_distance"] == 3.0  # clamped to the declared maximum
    assert wait_for(lambda: "parameters changed: approach_speed 0.2 -> 0.15, green_min_saturation 120 -> 90, "
                            "stop_distance 0.5 -> 3.0" in nodes.output(explorer), 20), nodes.output(explorer)[-2000:]
    assert ros_client.get_param(f"{name}/green_min_saturation") == 90
    client.close()


def test_return_home_sends_the_start_pose_and_reports_it(nodes, ros_client, tmp_path, clean_params):
    from geometry_msgs.msg import PoseStamped

    clean_params("/use_sim_time", True)
    report = tmp_path / "report.json"
    n = next(NAMES)
    goals = []
    ros_client.Subscriber("/move_base/received", PoseStamped,
                          lambda msg: goals.append((msg.pose.position.x, msg.pose.position.y)))
    nodes.start("rosrun", "minitask5", "sim", f"__name:=sim_h{n}", "_speed:=3.0", "_camera_width:=160",
                "_camera_height:=120")
    nodes.start("rosrun", "minitask5", "fake_move_base", "__name:=move_base", "_script:=[succeeded]", "_delay:=1.0")
    explorer = nodes.start("rosrun", "minitask5", "explorer", f"__name:=explorer_h{n}", f"_report_path:={report}",
                           "_time_limit:=6.0", "_return_home:=true")
    assert explorer.wait(90) == 0, nodes.output(explorer)[-3000:]  # it exits by itself after the return
    output = nodes.output(explorer)
    assert "mission over (time_limit)" in output and "returning to the start pose" in output
    assert "back at the start pose" in output
    written = json.loads(report.read_text())
    assert written["finished"] == "time_limit" and written["returned_home"] is True
    start = re.search(r"mission started in frame map at \((-?[\d.]+), (-?[\d.]+)\)", output)
    assert start and goals, output[-2000:]
    assert goals[-1] == pytest.approx((float(start.group(1)), float(start.group(2))), abs=0.01)


def test_a_late_move_base_is_used_once_it_appears_and_a_stalled_goal_is_given_up(
        nodes, ros_client, tmp_path, clean_params):
    from actionlib_msgs.msg import GoalStatus, GoalStatusArray

    clean_params("/use_sim_time", True)
    n = next(NAMES)
    statuses = []
    ros_client.Subscriber("/move_base/status", GoalStatusArray,
                          lambda msg: statuses.extend(s.status for s in msg.status_list))
    nodes.start("rosrun", "minitask5", "sim", f"__name:=sim_s{n}", "_speed:=2.0", "_camera_width:=160",
                "_camera_height:=120")
    explorer = nodes.start("rosrun", "minitask5", "explorer", f"__name:=explorer_s{n}",
                           f"_report_path:={tmp_path / 'r.json'}", "_goal_timeout:=4.0",
                           "_goal_min_speed:=0.0")  # goal_timeout alone, however long the goal's path
    assert wait_for(lambda: "no move_base action server at /move_base" in nodes.output(explorer), 60), \
        nodes.output(explorer)[-2000:]
    # the server comes only now, however long the explorer took to start (startup_delay: test_fake_move_base)
    nodes.start("rosrun", "minitask5", "fake_move_base", "__name:=move_base", "_script:=[hang]")
    assert wait_for(lambda: "still active after 4 s: tried again in" in nodes.output(explorer), 60), \
        nodes.output(explorer)[-2000:]  # the server came, took a goal that never ended: given up
    assert wait_for(lambda: GoalStatus.PREEMPTED in statuses, 10)


def test_without_a_map_frame_and_localise_never_the_explorer_works_in_odom(
        nodes, ros_client, tmp_path, clean_params):
    from nav_msgs.msg import OccupancyGrid

    clean_params("/use_sim_time", True)
    n = next(NAMES)
    nodes.start("rosrun", "minitask5", "sim", f"__name:=sim_o{n}", "_speed:=3.0", "_localization:=none",
                "_camera_width:=160", "_camera_height:=120")
    nodes.start("rosrun", "minitask5", "fake_move_base", "__name:=move_base", "_script:=[hang]")
    explorer = nodes.start("rosrun", "minitask5", "explorer", f"__name:=explorer_o{n}", "_localise:=never",
                           f"_report_path:={tmp_path / 'r.json'}")
    assert wait_for(lambda: "working in odom" in nodes.output(explorer), 60), nodes.output(explorer)[-2000:]
    # the mission starts on a later cycle, once the pose and a scan are in
    assert wait_for(lambda: "mission started in frame odom" in nodes.output(explorer), 30), \
        nodes.output(explorer)[-2000:]
    grid = ros_client.wait_for_message(f"/explorer_o{n}/map", OccupancyGrid, timeout=30)
    assert grid.header.frame_id == "odom"


def test_without_a_map_frame_the_explorer_localises_itself_and_publishes_map_to_odom(
        nodes, ros_client, tmp_path, clean_params):
    import tf2_ros

    clean_params("/use_sim_time", True)
    n = next(NAMES)
    nodes.start("rosrun", "minitask5", "sim", f"__name:=sim_l{n}", "_speed:=3.0", "_localization:=none",
                "_camera_width:=160", "_camera_height:=120")
    nodes.start("rosrun", "minitask5", "fake_move_base", "__name:=move_base", "_script:=[hang]")
    explorer = nodes.start("rosrun", "minitask5", "explorer", f"__name:=explorer_l{n}", "_initial_pose_x:=-1.5",
                           "_initial_pose_y:=4.2", f"_report_path:={tmp_path / 'r.json'}")
    assert wait_for(lambda: "localising by scan matching" in nodes.output(explorer), 60), \
        nodes.output(explorer)[-2000:]
    # as in the odom case: the mission starts on a later cycle
    assert wait_for(lambda: "mission started in frame map at (-1.50, 4.20)" in nodes.output(explorer), 30), \
        nodes.output(explorer)[-2000:]
    buffer = tf2_ros.Buffer()
    listener = tf2_ros.TransformListener(buffer)
    try:
        assert wait_for(lambda: buffer.can_transform("map", "odom", ros_client.Time(0)), 30)
        t = buffer.lookup_transform("map", "odom", ros_client.Time(0)).transform.translation
        assert (round(t.x, 1), round(t.y, 1)) == (-1.5, 4.2)  # odometry starts at 0 where the robot starts
    finally:
        listener.unregister()


def test_a_mission_that_gets_nowhere_ends_as_stuck(nodes, ros_client, tmp_path, clean_params):
    clean_params("/use_sim_time", True)
    report = tmp_path / "report.json"
    n = next(NAMES)
    nodes.start("rosrun", "minitask5", "sim", f"__name:=sim_k{n}", "_speed:=3.0", "_camera_rate:=0.0")
    nodes.start("rosrun", "minitask5", "fake_move_base", "__name:=move_base", "_script:=[hang]")
    explorer = nodes.start("rosrun", "minitask5", "explorer", f"__name:=explorer_k{n}", f"_report_path:={report}",
                           "_stuck_timeout:=8.0")
    assert explorer.wait(90) == 0, nodes.output(explorer)[-3000:]
    assert "no motion and no find for 8 s" in nodes.output(explorer)
    assert json.loads(report.read_text())["finished"] == "stuck"


@pytest.mark.parametrize("ranges, text", [
    ([1.0] * 100, "unusable scan (100 ranges, but"),  # 100 beams where the angles say 360
    ([float("inf")] * 360, "unusable scan (all 360 ranges are no return"),
    ([0.0] * 360, "unusable scan (all 360 ranges are no return"),  # an LDS-01 that sees nothing
    ([float("nan")] * 360, "unusable scan (none of the 360 ranges is a reading"),
])
def test_a_malformed_or_blind_scan_is_named_and_the_explorer_waits_without_driving(
        ranges, text, nodes, ros_client, tmp_path, clean_params):
    import math

    from geometry_msgs.msg import Twist
    from sensor_msgs.msg import LaserScan

    clean_params("/use_sim_time", True)
    n = next(NAMES)
    nodes.start("rosrun", "minitask5", "sim", f"__name:=sim_b{n}", "_speed:=1.0", "_camera_rate:=0.0")
    explorer = nodes.start("rosrun", "minitask5", "explorer", f"__name:=explorer_b{n}", f"scan:=/bad_scan_{n}",
                           f"cmd_vel:=/cmd_b{n}", f"_report_path:={tmp_path / 'r.json'}")
    drives = []
    ros_client.Subscriber(f"/cmd_b{n}", Twist, lambda m: drives.append((m.linear.x, m.angular.z)))
    publisher = ros_client.Publisher(f"/bad_scan_{n}", LaserScan, queue_size=1)

    def send_bad_scan():
        scan = LaserScan()
        scan.header.frame_id, scan.header.stamp = "base_scan", ros_client.Time.now()
        scan.angle_min, scan.angle_max, scan.angle_increment = 0.0, 2 * math.pi * 359 / 360, 2 * math.pi / 360
        scan.range_min, scan.range_max = 0.12, 3.5
        scan.ranges = ranges
        publisher.publish(scan)
        return text in nodes.output(explorer)

    assert wait_for(send_bad_scan, 60, period=0.5), nodes.output(explorer)[-2000:]
    assert explorer.poll() is None and "mission started" not in nodes.output(explorer)
    assert all(d == (0.0, 0.0) for d in drives)


def test_a_stale_laser_stops_the_robot_and_the_goal_comes_back_with_the_laser(nodes, ros_client, tmp_path,
                                                                              clean_params):
    import threading

    from geometry_msgs.msg import PoseStamped
    from sensor_msgs.msg import LaserScan

    clean_params("/use_sim_time", True)
    n = next(NAMES)
    goals = []
    ros_client.Subscriber("/move_base/received", PoseStamped, lambda m: goals.append(m.pose.position.x))
    relay = ros_client.Publisher(f"/relay_scan_{n}", LaserScan, queue_size=2)
    laser_on = threading.Event()
    laser_on.set()
    ros_client.Subscriber("/scan", LaserScan, lambda m: laser_on.is_set() and relay.publish(m), queue_size=2)
    nodes.start("rosrun", "minitask5", "sim", f"__name:=sim_l{n}", "_speed:=1.0", "_camera_rate:=0.0")
    nodes.start("rosrun", "minitask5", "fake_move_base", "__name:=move_base", "_script:=[hang]")
    explorer = nodes.start("rosrun", "minitask5", "explorer", f"__name:=explorer_l{n}", f"scan:=/relay_scan_{n}",
                           f"_report_path:={tmp_path / 'r.json'}")
    assert wait_for(lambda: goals, 60), nodes.output(explorer)[-2000:]
    laser_on.clear()  # the laser goes quiet
    assert wait_for(lambda: "old: stopped until a fresh one" in nodes.output(explorer), 20), \
        nodes.output(explorer)[-2000:]
    sent_before = len(goals)
    laser_on.set()
    assert wait_for(lambda: len(goals) > sent_before, 20), nodes.output(explorer)[-2000:]  # the goal is re-sent
    assert explorer.poll() is None


def test_unsupported_images_are_named_and_the_explorer_keeps_running(nodes, ros_client, tmp_path, clean_params):
    from sensor_msgs.msg import Image

    clean_params("/use_sim_time", True)
    n = next(NAMES)
    nodes.start("rosrun", "minitask5", "sim", f"__name:=sim_i{n}", "_speed:=1.0", "_camera_rate:=0.0")
    nodes.start("rosrun", "minitask5", "fake_move_base", "__name:=move_base", "_script:=[hang]")
    explorer = nodes.start("rosrun", "minitask5", "explorer", f"__name:=explorer_i{n}",
                           f"_camera_topic:=/odd_camera_{n}", f"_report_path:={tmp_path / 'r.json'}")
    publisher = ros_client.Publisher(f"/odd_camera_{n}", Image, queue_size=1)

    def send(encoding, width, height, step, size):
        image = Image(encoding=encoding, width=width, height=height, step=step, data=bytes(size))
        image.header.frame_id, image.header.stamp = "camera_rgb_optical_frame", ros_client.Time.now()
        publisher.publish(image)

    topic = f"/odd_camera_{n}: image dropped: "
    for encoding, width, height, step, size, text in (
            ("mono16", 64, 48, 128, 128 * 48, "field encoding is 'mono16'; need one of rgb8, bgr8"),
            ("bayer_rggb8", 64, 48, 64, 64 * 48, "field encoding is 'bayer_rggb8'"),
            ("rgb8", 0, 0, 0, 0, "fields width and height are 0 x 0"),
            ("rgb8", 640, 480, 1920, 100, "field data holds 100 bytes, but height 480 x step 1920 makes 921600")):
        assert wait_for(lambda: send(encoding, width, height, step, size) or topic + text in nodes.output(explorer),
                        60, period=0.5), nodes.output(explorer)[-2000:]
    assert explorer.poll() is None and "mission started" in nodes.output(explorer)


def test_a_frozen_or_dark_camera_stops_the_robot_until_usable_images_return(
        nodes, ros_client, tmp_path, clean_params):
    import numpy as np
    from move_base_msgs.msg import MoveBaseActionGoal
    from sensor_msgs.msg import Image

    clean_params("/use_sim_time", True)
    n = next(NAMES)
    from actionlib_msgs.msg import GoalID

    goals, cancels = [], []
    ros_client.Subscriber("/move_base/goal", MoveBaseActionGoal, lambda m: goals.append(m.goal_id.id))
    ros_client.Subscriber("/move_base/cancel", GoalID, lambda m: cancels.append(m.id))
    relay = ros_client.Publisher(f"/relay_camera_{n}", Image, queue_size=2)
    mode, last = ["live"], []

    def forward(msg):  # the camera as a lab might see it: live, stuck on its last picture, or dark
        if mode[0] == "live":
            last[:] = [msg]
            relay.publish(msg)
        elif mode[0] == "freeze" and last:
            frozen = last[0]
            frozen.header.stamp = msg.header.stamp
            relay.publish(frozen)
        elif mode[0] == "dark":
            msg.data = (np.frombuffer(msg.data, np.uint8) // 10).tobytes()
            relay.publish(msg)

    ros_client.Subscriber("/camera/rgb/image_raw", Image, forward, queue_size=2)
    nodes.start("rosrun", "minitask5", "sim", f"__name:=sim_c{n}", "_speed:=1.0", "_camera_width:=160",
                "_camera_height:=120")
    nodes.start("rosrun", "minitask5", "navigator", "__name:=navigator", f"_map_topic:=/explorer_c{n}/map",
                f"_keepout_topic:=/explorer_c{n}/keepout")
    explorer = nodes.start("rosrun", "minitask5", "explorer", f"__name:=explorer_c{n}",
                           f"_camera_topic:=/relay_camera_{n}", f"_report_path:={tmp_path / 'r.json'}")
    assert wait_for(lambda: goals, 60), nodes.output(explorer)[-2000:]
    for fault, text in (("freeze", "frozen image ignored"), ("dark", "dark image ignored")):
        cancels_before = len(cancels)
        mode[0] = fault
        assert wait_for(lambda: text in nodes.output(explorer), 30), nodes.output(explorer)[-2000:]
        assert wait_for(lambda: len(cancels) > cancels_before, 30)  # the goal is cancelled: the robot stops
        assert wait_for(lambda: nodes.output(explorer).count("no usable image on /relay_camera") >= 1, 30), \
            nodes.output(explorer)[-2000:]
        sent_before = len(goals)
        mode[0] = "live"
        assert wait_for(lambda: len(goals) > sent_before, 30), nodes.output(explorer)[-2000:]  # driving again
    assert explorer.poll() is None


def test_a_scan_connection_the_publisher_closes_is_made_again(nodes, ros_client, tmp_path):
    """rospy does not reconnect a subscriber whose publisher closed the connection (a network blip)."""
    from sensor_msgs.msg import LaserScan

    n = next(NAMES)
    explorer = nodes.start("rosrun", "minitask5", "explorer", f"__name:=explorer_w{n}", f"scan:=/watched_scan_{n}",
                           f"cmd_vel:=/cmd_w{n}", f"_report_path:={tmp_path / 'r.json'}")
    publisher = ros_client.Publisher(f"/watched_scan_{n}", LaserScan, queue_size=1)
    assert wait_for(lambda: publisher.get_num_connections() > 0, 60), nodes.output(explorer)[-2000:]
    for connection in list(publisher.impl.connections):
        connection.close()
    assert wait_for(lambda: publisher.get_num_connections() == 0, 10)
    assert wait_for(lambda: publisher.get_num_connections() > 0, 30), nodes.output(explorer)[-2000:]
    assert f"/watched_scan_{n} has a publisher but no connection to it" in nodes.output(explorer)
    assert explorer.poll() is None
