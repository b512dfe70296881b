"""A synced mission starts at once: sim time does not sit at 0 waiting for a heartbeat that cannot come.

Before, a node whose decision timer was made after /clock had passed the simulator's sync lag never
fired (its first cycle was beyond the time the simulator would let through), and every mission waited
out the 30 s startup timeout at sim time 0. Here that timeout is 600 s, so a hang would be plain: sim
time must reach 5 s within 60 s of wall time after roslaunch (it takes a few seconds).
"""
import threading
import time

import yaml

from conftest import REPO
from helpers import wait_for


def test_sim_time_moves_as_soon_as_the_nodes_are_up(nodes, ros_client, clean_params, tmp_path):
    from rosgraph_msgs.msg import Clock

    params = yaml.safe_load((REPO / "config" / "sim.yaml").read_text())
    params["sync_startup_timeout"] = 600.0
    (tmp_path / "sim.yaml").write_text(yaml.safe_dump(params))
    latest = {"t": 0.0}
    lock = threading.Lock()

    def store(msg):
        with lock:
            latest["t"] = max(latest["t"], msg.clock.to_sec())

    clock = ros_client.Subscriber("/clock", Clock, store)
    clean_params("/use_sim_time", True)
    started = time.monotonic()
    launch = nodes.start("roslaunch", "minitask5", "mission.launch", "seed:=2", "time_limit:=30",
                         f"sim_params:={tmp_path / 'sim.yaml'}", f"report_path:={tmp_path / 'report.json'}")
    try:
        assert wait_for(lambda: latest["t"] >= 5.0, 60), (latest, nodes.output(launch)[-2000:])
        print(f"sim time 5 s reached {time.monotonic() - started:.1f} s of wall time after roslaunch")
    finally:
        clock.unregister()
