"""A compressed camera, as the Waffle Pi's raspicam_node sends it (sensor_msgs/CompressedImage, JPEG).

The simulator publishes only camera/rgb/image_raw/compressed; the explorer, told
``~camera_transport: compressed``, reads it and finds the hydrant 1.4 m ahead of it.
"""
import itertools
import re
from pathlib import Path

from helpers import wait_for

WORLDS = Path(__file__).resolve().parents[1] / "data" / "worlds"
NAMES = itertools.count()
FOUND = re.compile(r"Found red object 1 at \((-?[0-9.]+), (-?[0-9.]+)\)")


def test_the_explorer_finds_an_object_in_jpeg_images(nodes, ros_client, clean_params, tmp_path):
    clean_params("/use_sim_time", True)
    n = next(NAMES)
    nodes.start("rosrun", "minitask5", "sim", f"__name:=sim_c{n}", f"_world:={WORLDS / 'room_red_ahead.yaml'}",
                "_speed:=1.0", "_camera_transport:=compressed", "_camera_jpeg_quality:=60")
    nodes.start("rosrun", "minitask5", "fake_move_base", "__name:=move_base", "_script:=[hang]")
    explorer = nodes.start("rosrun", "minitask5", "explorer", f"__name:=explorer_c{n}",
                           "_camera_transport:=compressed", f"_report_path:={tmp_path / 'report.json'}")
    assert wait_for(lambda: FOUND.search(nodes.output(explorer)), 90), nodes.output(explorer)[-3000:]
    x, y = (float(v) for v in FOUND.search(nodes.output(explorer)).groups())
    assert abs(x - 1.4) < 0.5 and abs(y) < 0.5, (x, y)
    published = dict(ros_client.get_published_topics())
    assert published.get("/camera/rgb/image_raw/compressed") == "sensor_msgs/CompressedImage"
    assert "/camera/rgb/image_raw" not in published  # only the compressed stream, as raspicam_node
    assert "image dropped" not in nodes.output(explorer)
