"""config/move_base and launch/navigation.launch: the explorer's tiles reach both of move_base's costmaps.

move_base is not installed here: the launch file is loaded (not run) through roslaunch's own parser.
"""
from pathlib import Path

import pytest
from ros_modules import ros_module

from minitask5.robot import WAFFLE

LAUNCH = Path(__file__).resolve().parents[2] / "launch" / "navigation.launch"


def navigation_params(**args):
    roslaunch_config = ros_module("roslaunch.config")
    argv = [f"{name}:={value}" for name, value in args.items()]
    config = roslaunch_config.load_config_default([(str(LAUNCH), argv)], None, verbose=False)
    return {name: p.value for name, p in config.params.items()}


@pytest.mark.parametrize("model", ["waffle", "waffle_pi", "burger"])
def test_navigation_launch_wires_the_keepout_grid_and_cloud(model):
    p = navigation_params(model=model)
    plugins = {layer["name"]: layer["type"] for layer in p["/move_base/global_costmap/plugins"]}
    assert plugins["keepout_layer"] == "costmap_2d::StaticLayer"
    assert p["/move_base/global_costmap/keepout_layer/map_topic"] == "/explorer/keepout"
    assert p["/move_base/global_costmap/keepout_layer/use_maximum"] is True
    assert p["/move_base/global_costmap/static_layer/map_topic"] == "/map"
    local = {layer["name"]: layer["type"] for layer in p["/move_base/local_costmap/plugins"]}
    assert local["tile_layer"] == "costmap_2d::ObstacleLayer"
    prefix = "/move_base/local_costmap/tile_layer/tiles/"
    tiles = {name[len(prefix):]: value for name, value in p.items() if name.startswith(prefix)}
    assert tiles["topic"] == "/explorer/keepout_cloud" and tiles["marking"] and not tiles["clearing"]
    assert tiles["data_type"] == "PointCloud2" and tiles["max_obstacle_height"] > 0.1  # explorer's z default
    assert p["/move_base/local_costmap/tile_layer/footprint_clearing_enabled"] is False  # nothing clears tiles
    speed_limit = 0.22 if model == "burger" else WAFFLE.max_linear_speed
    assert p["/move_base/DWAPlannerROS/max_vel_x"] <= speed_limit


def test_the_waffle_footprint_is_the_simulated_body():
    p = navigation_params(model="waffle")
    xs = [x for x, _ in p["/move_base/local_costmap/footprint"]]
    ys = [y for _, y in p["/move_base/local_costmap/footprint"]]
    assert max(xs) == pytest.approx(WAFFLE.footprint_center_x + WAFFLE.length / 2, abs=0.005)
    assert min(xs) == pytest.approx(WAFFLE.footprint_center_x - WAFFLE.length / 2, abs=0.005)
    assert max(ys) == pytest.approx(WAFFLE.width / 2, abs=0.005)


def test_topic_and_map_arguments_reach_move_base():
    p = navigation_params(map_topic="/explorer/map", explorer="/robot1/explorer")
    assert p["/move_base/global_costmap/static_layer/map_topic"] == "/explorer/map"
    assert p["/move_base/global_costmap/keepout_layer/map_topic"] == "/robot1/explorer/keepout"
    assert p["/move_base/local_costmap/tile_layer/tiles/topic"] == "/robot1/explorer/keepout_cloud"
