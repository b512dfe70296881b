"""Launch files loaded through roslaunch's own parser (nothing is run): arguments reach the nodes."""
from pathlib import Path

from ros_modules import ros_module

LAUNCH = Path(__file__).resolve().parents[2] / "launch"


def load(name, **args):
    roslaunch_config = ros_module("roslaunch.config")
    argv = [f"{key}:={value}" for key, value in args.items()]
    config = roslaunch_config.load_config_default([(str(LAUNCH / name), argv)], None, verbose=False)
    return {p: v.value for p, v in config.params.items()}, {n.name: n for n in config.nodes}


def test_mission_plans_on_the_explorers_grid_unless_given_a_map():
    params, nodes = load("mission.launch")
    assert params["/navigator/map_topic"] == "/explorer/map" and "map_server" not in nodes
    params, nodes = load("mission.launch", navigator_map="/tmp/some_map.yaml")
    assert params["/navigator/map_topic"] == "/map"
    assert nodes["map_server"].type == "serve_map" and nodes["map_server"].args == "/tmp/some_map.yaml"
    assert "/explorer/prebuilt_map_topic" not in params or params["/explorer/prebuilt_map_topic"] == ""


def test_explorer_overrides_load_on_top_of_the_defaults():
    overrides = LAUNCH.parent / "config" / "original_design.yaml"
    params, _ = load("mission.launch", explorer_overrides=str(overrides))
    assert params["/explorer/resolution"] == 0.5 and params["/explorer/goal_hold_time"] == 1.0
    assert params["/explorer/rate"] == 10.0  # everything else from config/explorer.yaml
    params, _ = load("mission.launch")
    assert params["/explorer/resolution"] == 0.05


def test_the_prebuilt_map_mission_seeds_the_explorer():
    params, nodes = load("mission_map.launch")
    assert params["/explorer/prebuilt_map_topic"] == "/map" and params["/navigator/map_topic"] == "/map"
    assert nodes["map_server"].args.endswith("comp4034_training.yaml")
