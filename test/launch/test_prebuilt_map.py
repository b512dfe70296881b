"""A prebuilt map: serve_map serves it (map_publisher here, where map_server is not installed) and the
explorer starts its grid from it."""
import itertools
from pathlib import Path

import numpy as np
from helpers import wait_for

MAP = Path(__file__).resolve().parents[2] / "config" / "maps" / "comp4034_training" / "comp4034_training.yaml"
NAMES = itertools.count()


def test_serve_map_falls_back_to_map_publisher_and_the_explorer_starts_from_the_map(
        nodes, ros_client, clean_params, tmp_path):
    from nav_msgs.msg import OccupancyGrid

    from minitask5.maps import load_map

    clean_params("/use_sim_time", True)
    n = next(NAMES)
    topic = f"/prebuilt_{n}"
    server = nodes.start("rosrun", "minitask5", "serve_map", str(MAP), f"__name:=map_server_{n}", f"map:={topic}")
    served = ros_client.wait_for_message(topic, OccupancyGrid, timeout=30)
    expected = load_map(str(MAP))
    assert (served.info.width, served.info.height) == (expected.width, expected.height)
    assert "map_server is not installed" in nodes.output(server)
    nodes.start("rosrun", "minitask5", "sim", f"__name:=sim_m{n}", "_speed:=2.0", "_camera_width:=160",
                "_camera_height:=120")
    nodes.start("rosrun", "minitask5", "fake_move_base", "__name:=move_base", "_script:=[hang]")
    explorer = nodes.start("rosrun", "minitask5", "explorer", f"__name:=explorer_m{n}",
                           f"_prebuilt_map_topic:={topic}", f"_report_path:={tmp_path / 'r.json'}")
    assert wait_for(lambda: "grid seeded from" in nodes.output(explorer), 60), nodes.output(explorer)[-2000:]
    grid = ros_client.wait_for_message(f"/explorer_m{n}/map", OccupancyGrid, timeout=30)
    data = np.asarray(grid.data, dtype=np.int8)
    # the whole arena is known at once, far beyond what the laser saw from the start pose
    assert (data >= 0).sum() * grid.info.resolution ** 2 > 60.0
    assert (data >= 65).sum() > 0.5 * (np.asarray(served.data) == 100).sum()  # its walls, as occupied
