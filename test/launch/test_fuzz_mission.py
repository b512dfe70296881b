"""A mission that malformed messages rain on: every topic the explorer and the navigator subscribe to.

While a mission runs on the training world, a few hundred random, malformed messages are published
(seeded): scans whose ranges do not fit their angles or hold NaN limits, images whose data, step or
encoding do not add up, CameraInfo with zero or NaN focal lengths, grids whose size does not match
their data, goals with NaN poses or zero quaternions, NaN transforms, action status for goals nobody
sent. The nodes must name and drop them and go on deciding: no heartbeat gap over 3 s of wall time,
no collision, and the mission ends by itself with a report.
"""
import json
import math
import random
import time

from helpers import Recorder, wait_for

MESSAGES = 300


def malformed(rng: random.Random, now):
    """One (topic, message) pair, chosen and filled at random."""
    from actionlib_msgs.msg import GoalStatus, GoalStatusArray
    from geometry_msgs.msg import PoseStamped, TransformStamped
    from move_base_msgs.msg import MoveBaseActionGoal
    from nav_msgs.msg import OccupancyGrid
    from sensor_msgs.msg import CameraInfo, Image, LaserScan
    from tf2_msgs.msg import TFMessage

    odd = [math.nan, math.inf, -math.inf, -1.0, 0.0, 1e30]
    kind = rng.choice(["scan", "image", "info", "map", "keepout", "goal", "simple", "tf", "status"])
    if kind == "scan":
        msg = LaserScan(angle_min=rng.choice([0.0, math.nan]), angle_max=rng.choice([6.27, -1.0, math.inf]),
                        angle_increment=rng.choice([0.0175, 0.0, math.nan, -0.0175]),
                        range_min=rng.choice([0.12, math.nan, 5.0]), range_max=rng.choice([3.5, 0.0, -3.5]),
                        ranges=[rng.choice(odd + [1.0]) for _ in range(rng.choice([0, 1, 90, 360, 2000]))])
        msg.header.frame_id, msg.header.stamp = rng.choice(["base_scan", "", "no_such_frame"]), now
        return "/scan", msg
    if kind == "image":
        width, height = rng.choice([(640, 480), (0, 0), (3, 2), (100000, 1)])
        msg = Image(width=width, height=height, encoding=rng.choice(["rgb8", "bgr8", "mono16", "nonsense", ""]),
                    step=rng.choice([width * 3, 0, 7]), data=bytes(rng.choice([0, 100, 18])))
        msg.header.frame_id, msg.header.stamp = "camera_rgb_optical_frame", now
        return "/camera/rgb/image_raw", msg
    if kind == "info":
        msg = CameraInfo(width=rng.choice([640, 0]), height=rng.choice([480, 0]),
                         K=[rng.choice(odd + [320.0]) for _ in range(9)])
        return "/camera/rgb/camera_info", msg
    if kind in ("map", "keepout"):
        msg = OccupancyGrid()
        msg.info.width, msg.info.height = rng.choice([(10, 10), (0, 5), (100000, 100000)])
        msg.info.resolution = rng.choice([0.05, 0.0, math.nan, -1.0])
        msg.info.origin.position.x = rng.choice([0.0, math.nan, math.inf])
        msg.info.origin.orientation.w = rng.choice([1.0, 0.0])
        msg.data = [rng.choice([0, 100, -1]) for _ in range(rng.choice([0, 7, 100]))]
        msg.header.frame_id = "map"
        return f"/explorer/{kind}", msg
    if kind in ("goal", "simple"):
        pose = PoseStamped()
        pose.header.frame_id, pose.header.stamp = rng.choice(["map", "", "nowhere"]), now
        pose.pose.position.x, pose.pose.position.y = rng.choice(odd), rng.choice(odd)
        q = pose.pose.orientation
        q.x, q.y, q.z, q.w = [rng.choice([0.0, math.nan]) for _ in range(4)]
        if kind == "simple":
            return "/move_base_simple/goal", pose
        goal = MoveBaseActionGoal()
        goal.header.stamp, goal.goal_id.stamp, goal.goal_id.id = now, now, f"fuzz-{rng.random()}"
        goal.goal.target_pose = pose
        return "/move_base/goal", goal
    if kind == "tf":
        t = TransformStamped()
        t.header.frame_id, t.child_frame_id, t.header.stamp = "map", rng.choice(["odom", "fuzz_frame"]), now
        t.transform.translation.x = rng.choice([math.nan, math.inf])
        t.transform.rotation.w = rng.choice([math.nan, 0.0, 5.0])
        return "/tf", TFMessage([t])
    status = GoalStatusArray()
    status.header.stamp = now
    status.status_list = [GoalStatus(status=rng.choice([1, 3, 4, 200]), text="fuzz")]
    status.status_list[0].goal_id.id = f"unknown-{rng.random()}"
    return "/move_base/status", status


def test_a_mission_goes_on_through_hundreds_of_malformed_messages(nodes, ros_client, clean_params, tmp_path):
    from std_msgs.msg import Header

    clean_params("/use_sim_time", True)
    beats = {node: Recorder(ros_client, f"/{node}/heartbeat", Header, lambda m: time.monotonic())
             for node in ("explorer", "navigator")}
    launch = nodes.start("roslaunch", "minitask5", "mission.launch", "seed:=4", "time_limit:=150",
                         f"report_path:={tmp_path / 'report.json'}", f"stats_path:={tmp_path / 'stats.json'}")
    assert wait_for(lambda: all(len(b.snapshot()) > 20 for b in beats.values()), 90), nodes.output(launch)[-3000:]
    rng = random.Random(16)
    publishers = {}
    started = time.monotonic()
    for _ in range(MESSAGES):
        topic, msg = malformed(rng, ros_client.Time.now())
        if topic not in publishers:
            publishers[topic] = ros_client.Publisher(topic, type(msg), queue_size=10)
        publishers[topic].publish(msg)
        time.sleep(0.1)
    fuzzed = (started, time.monotonic())
    assert wait_for(lambda: launch.poll() is not None, 600), nodes.output(launch)[-3000:]
    log = nodes.output(launch)
    for node, recorder in beats.items():
        times = [t for t in recorder.snapshot() if fuzzed[0] - 1.0 <= t <= fuzzed[1] + 1.0]
        gaps = [b - a for a, b in zip(times, times[1:])]
        # liveness, not speed: a cycle stuck on a malformed message leaves gaps of tens of seconds; a machine
        # loaded twice over (CI beside an evaluation) stretched a healthy one to 2 s
        assert times and max(gaps) <= 3.0, (node, max(gaps, default=None), len(times))
        recorder.close()
    report = json.loads((tmp_path / "report.json").read_text())
    stats = json.loads((tmp_path / "stats.json").read_text())
    assert report["finished"] in ("explored", "unreachable", "time_limit"), log[-3000:]
    assert stats["collisions"] == 0, stats["contacts"]
    assert "image dropped" in log and "unusable scan" in log and "grid ignored" in log
    for publisher in publishers.values():
        publisher.unregister()
