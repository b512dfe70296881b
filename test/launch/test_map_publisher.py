"""The map_publisher node serves rasterised worlds and map_server files on /map."""
import subprocess
import time

import pytest

from minitask5.maps import FREE, OCCUPIED


def wait_for_map(rospy, topic="/map", timeout=30.0):
    from nav_msgs.msg import OccupancyGrid

    return rospy.wait_for_message(topic, OccupancyGrid, timeout=timeout)


def value_at(msg, x, y):
    col = int((x - msg.info.origin.position.x) / msg.info.resolution)
    row = int((y - msg.info.origin.position.y) / msg.info.resolution)
    return msg.data[row * msg.info.width + col]


def test_serves_a_world_by_name(nodes, ros_client):
    nodes.start("rosrun", "minitask5", "map_publisher", "_world:=comp4034_training",
                "__name:=map_from_world", "map:=/world_map")
    msg = wait_for_map(ros_client, "/world_map")
    assert msg.header.frame_id == "map"
    assert msg.info.resolution == pytest.approx(0.05)
    assert value_at(msg, -1.5, 4.2) == FREE  # spawn
    assert value_at(msg, -2.101, 0.171) == OCCUPIED  # west wall


def test_serves_a_map_server_yaml(nodes, ros_client, tmp_path):
    made = subprocess.run(["rosrun", "minitask5", "world_to_map", "comp4034_training", str(tmp_path),
                           "--resolution", "0.1"], capture_output=True, text=True, timeout=60)
    assert made.returncode == 0, made.stderr
    assert '"free_area_m2"' in made.stdout
    nodes.start("rosrun", "minitask5", "map_publisher", f"_map:={tmp_path / 'comp4034_training.yaml'}",
                "__name:=map_from_file", "map:=/file_map")
    msg = wait_for_map(ros_client, "/file_map")
    assert msg.info.resolution == pytest.approx(0.1)
    assert value_at(msg, -1.5, 4.2) == FREE
    assert value_at(msg, 2.199, 4.872) == OCCUPIED  # north wall


def test_refuses_to_start_without_a_source_and_says_why(nodes):
    proc = nodes.start("rosrun", "minitask5", "map_publisher", "__name:=map_without_source")
    deadline = time.monotonic() + 30
    while proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.1)
    assert proc.returncode == 1
    assert "set exactly one of ~map" in nodes.output(proc)


def test_names_the_bad_world_file(nodes, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nrobot: {pose: [0, 0]}\n")
    proc = nodes.start("rosrun", "minitask5", "map_publisher", f"_world:={bad}", "__name:=map_bad_world")
    proc.wait(30)
    assert proc.returncode == 1
    assert "bad.yaml: robot: field 'pose': must be a list of 3 numbers" in nodes.output(proc)
