"""The sim node as a process: outputs, bad parameters, stats on shutdown, pacing by heartbeats, the held start."""
import contextlib
import itertools
import json
import math
import signal
import time

import pytest
from helpers import wait_for

NAMES = itertools.count()


def start_sim(nodes, *params):
    # a fresh node name per start: private parameters of an earlier node stay on the master
    return nodes.start("rosrun", "minitask5", "sim", f"__name:=sim_{next(NAMES)}", *params)


def wait_exit(proc, timeout=60.0):
    deadline = time.monotonic() + timeout
    while proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    return proc.returncode


def test_bad_parameter_is_refused_with_its_name(nodes):
    proc = start_sim(nodes, "_speed:=-2.0")
    assert wait_exit(proc) == 1
    assert "parameter ~speed: must be >= 0.0 x, got -2.0" in nodes.output(proc)


def test_bad_world_is_refused_with_file_and_field(nodes, tmp_path):
    bad = tmp_path / "w.yaml"
    bad.write_text("name: w\nrobot: {pose: [0, 0, 0]}\ntiles: [{center: [0, 0], size: [0.5, 0.5], yaw: north}]\n")
    proc = start_sim(nodes, f"_world:={bad}")
    assert wait_exit(proc) == 1
    assert "w.yaml: tiles[0]: field 'yaw': must be a number" in nodes.output(proc)


def test_no_return_as_zero_and_stats_written_on_ctrl_c(nodes, ros_client, tmp_path):
    from sensor_msgs.msg import LaserScan
    from std_msgs.msg import String

    stats_path = tmp_path / "out" / "stats.json"
    proc = start_sim(nodes, "_speed:=4.0", "_laser_no_return_zero:=true", "_camera_rate:=0.0",
                     f"_stats_path:={stats_path}")
    scan = ros_client.wait_for_message("/scan", LaserScan, timeout=20.0)
    ranges = list(scan.ranges)
    assert 0.0 in ranges and not any(math.isinf(r) for r in ranges)
    live = json.loads(ros_client.wait_for_message("/sim/stats", String, timeout=20.0).data)
    assert live["world"] == "comp4034_training" and live["collisions"] == 0
    proc.send_signal(signal.SIGINT)
    assert wait_exit(proc) == 0
    written = json.loads(stats_path.read_text())
    assert written["sim_time_s"] >= live["sim_time_s"] > 0
    assert set(written) >= {"path_length_m", "collisions", "tile_entries", "contacts", "entries"}
    assert not list(stats_path.parent.glob(".stats.json.*"))  # no temporary file left behind


def test_sim_time_never_outruns_a_synced_heartbeat(nodes, ros_client):
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import Header

    seen = []
    clock_sub = ros_client.Subscriber("/clock", Clock, lambda msg: seen.append(msg.clock.to_sec()))
    beat = ros_client.Publisher("/pacing_test/heartbeat", Header, queue_size=1, latch=True)
    beat.publish(Header(stamp=ros_client.Time.from_sec(0.0)))
    try:
        start_sim(nodes, "_speed:=0.0", "_camera_rate:=0.0", "_sync_topics:=[/pacing_test/heartbeat]",
                  "_sync_lag:=0.25", "_sync_timeout:=30.0")
        # as fast as possible, yet held by the heartbeat at 0 s: it gets to 0.25 s and stays there
        assert wait_for(lambda: seen and max(seen) >= 0.24, 60)  # however slowly the machine starts it
        time.sleep(2.0)
        assert max(seen) == pytest.approx(0.25, abs=0.011)
        beat.publish(Header(stamp=ros_client.Time.from_sec(3.0)))
        assert wait_for(lambda: max(seen) >= 3.24, 30)
        time.sleep(1.0)
        assert max(seen) == pytest.approx(3.25, abs=0.011)
    finally:
        clock_sub.unregister()
        beat.unregister()


@contextlib.contextmanager
def clock_and_a_reader_that_never_connects(ros_client, topic: str, msg_type: str):
    """(sim times seen on /clock, a callable that unregisters the reader): a subscriber of ``topic`` that the
    master lists but that never connects (its node's address refuses), unregistered at the end."""
    import rosgraph
    from rosgraph_msgs.msg import Clock

    seen = []
    clock_sub = ros_client.Subscriber("/clock", Clock, lambda msg: seen.append(msg.clock.to_sec()))
    reader, reader_api = rosgraph.Master("/gate_test_reader"), "http://127.0.0.1:1/"
    reader.registerSubscriber(topic, msg_type, reader_api)
    try:
        yield seen, lambda: reader.unregisterSubscriber(topic, reader_api)
    finally:
        clock_sub.unregister()
        reader.unregisterSubscriber(topic, reader_api)


def test_sim_time_starts_only_once_every_subscriber_is_connected(nodes, ros_client):
    from std_msgs.msg import Header

    beat = ros_client.Publisher("/gate_test/heartbeat", Header, queue_size=1, latch=True)
    beat.publish(Header(stamp=ros_client.Time.from_sec(100.0)))  # heard, and never in the way
    try:
        with clock_and_a_reader_that_never_connects(ros_client, "/scan", "sensor_msgs/LaserScan") as (seen, leave):
            proc = start_sim(nodes, "_speed:=0.0", "_camera_rate:=0.0", "_sync_topics:=[/gate_test/heartbeat]",
                             "_sync_startup_timeout:=60.0")
            assert wait_for(lambda: seen, 60)
            time.sleep(3.0)
            assert max(seen) == 0.0, "sim time ran before /scan's subscriber was connected"
            leave()  # it has gone: nothing left to wait for
            assert wait_for(lambda: max(seen) > 1.0, 30)
            assert "sim time held at its start until connected: /scan" in nodes.output(proc)
            assert "every subscriber connected after" in nodes.output(proc)
    finally:
        beat.unregister()


def test_sim_time_starts_after_the_startup_timeout_when_a_subscriber_never_connects(nodes, ros_client):
    with clock_and_a_reader_that_never_connects(ros_client, "/tf", "tf2_msgs/TFMessage") as (seen, _):
        proc = start_sim(nodes, "_speed:=0.0", "_camera_rate:=0.0", "_sync_topics:=[/gate_test/silent]",
                         "_sync_startup_timeout:=4.0")
        assert wait_for(lambda: seen and max(seen) > 1.0, 60)
        assert "starting after 4 s (wall) though /tf is not connected yet" in nodes.output(proc)
