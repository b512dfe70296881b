"""World loader: a valid world, each class of invalid world, name resolution."""
import copy
import math
from pathlib import Path

import pytest
import yaml

from minitask5.common.geometry import Circle, Polygon
from minitask5.world import (WorldError, available_worlds, load_world, open_world, parse_world,
                             resolve_world_path)

REPO = Path(__file__).resolve().parents[2]
TRAINING = REPO / "worlds" / "comp4034_training.yaml"

MINIMAL = {
    "name": "tiny",
    "robot": {"pose": [0.0, 0.0, 0.0]},
    "walls": [{"center": [0.0, 2.0], "size": [4.0, 0.1]}],
    "obstacles": [{"id": "can", "shape": "cylinder", "center": [1.0, 1.0], "radius": 0.05, "height": 0.2}],
    "objects": [{"id": "box", "kind": "green", "shape": "box", "center": [-1.0, 1.0],
                 "size": [0.5, 0.5], "height": 1.0}],
    "tiles": [{"center": [0.0, -1.0], "size": [0.5, 0.5]}],
}


def world_with(**changes):
    data = copy.deepcopy(MINIMAL)
    data.update(changes)
    return data


def error_of(data, source="bad.yaml"):
    with pytest.raises(WorldError) as info:
        parse_world(data, source)
    return str(info.value)


def test_training_world_loads_with_the_documented_contents():
    world = load_world(TRAINING)
    assert world.name == "comp4034_training"
    assert (world.robot_pose.x, world.robot_pose.y, world.robot_pose.yaw) == (-1.5, 4.2, 0.0)
    assert len(world.walls) == 21
    assert sorted(o.kind for o in world.objects) == ["green", "green", "red", "red"]
    assert len(world.tiles) == 4
    postbox = next(o for o in world.obstacles if o.id == "postbox")
    assert postbox.shape == "box" and postbox.height == 1.2
    xmin, ymin, xmax, ymax = world.bounds()
    assert 8.5 < xmax - xmin < 9.0 and 9.3 < ymax - ymin < 9.7


def test_defaults_fill_yaw_height_and_colors():
    world = parse_world(world_with())
    wall = world.walls[0]
    assert wall.yaw == 0.0 and wall.height == 2.5 and wall.color == (0.5, 0.5, 0.5)
    assert world.objects[0].color == (0.0, 0.7, 0.0)
    assert world.tiles[0].color == (0.0, 0.0, 1.0)
    assert world.obstacles[0].kind is None and world.objects[0].kind == "green"


def test_footprints_are_polygons_and_circles_in_map_coordinates():
    world = parse_world(world_with(walls=[{"center": [1.0, 2.0], "size": [2.0, 0.2], "yaw": math.pi / 2}]))
    wall = world.walls[0].footprint
    assert isinstance(wall, Polygon)
    xmin, ymin, xmax, ymax = wall.bounds()
    assert (xmin, xmax) == pytest.approx((0.9, 1.1)) and (ymin, ymax) == pytest.approx((1.0, 3.0))
    can = world.obstacles[0].footprint
    assert isinstance(can, Circle) and can.radius == 0.05 and can.center == (1.0, 1.0)


def test_frozen_dataclasses_cannot_be_changed():
    world = parse_world(world_with())
    with pytest.raises(AttributeError):
        world.name = "other"


@pytest.mark.parametrize("data, expected", [
    (world_with(colour=[1, 0, 0]), "top level: field 'colour': unknown key"),
    (world_with(walls=[{"center": [0, 0], "size": [1, 0.1], "heigth": 2}]),
     "walls[0]: field 'heigth': unknown key"),
    (world_with(robot={"pose": [0, 0, 0], "speed": 1}), "robot: field 'speed': unknown key"),
])
def test_unknown_key_is_named(data, expected):
    assert expected in error_of(data)


@pytest.mark.parametrize("data, expected", [
    ({k: v for k, v in MINIMAL.items() if k != "name"}, "top level: field 'name': missing required field"),
    ({k: v for k, v in MINIMAL.items() if k != "robot"}, "top level: field 'robot': missing required field"),
    (world_with(tiles=[{"center": [0, 0]}]), "tiles[0]: field 'size': missing required field"),
    (world_with(objects=[{"id": "h", "kind": "red", "shape": "cylinder", "center": [0, 0], "height": 1}]),
     "objects[0] (id 'h'): field 'radius': missing required field"),
])
def test_missing_field_is_named(data, expected):
    assert expected in error_of(data)


@pytest.mark.parametrize("data, expected", [
    (world_with(name=5), "field 'name': must be a non-empty string"),
    (world_with(name="Has Spaces"), "field 'name': must match [a-z0-9_]+"),
    (world_with(robot={"pose": [0, 0]}), "robot: field 'pose': must be a list of 3 numbers"),
    (world_with(walls=[{"center": "0,0", "size": [1, 0.1]}]), "walls[0]: field 'center': must be a list"),
    (world_with(walls=[{"center": [0, 0], "size": [1, 0.1], "height": "tall"}]),
     "walls[0]: field 'height': must be a number, got str"),
    (world_with(walls=[{"center": [0, 0], "size": [1, 0.1], "yaw": True}]), "field 'yaw': must be a number"),
    (world_with(walls={"center": [0, 0]}), "top level: field 'walls': must be a list"),
    (world_with(tiles=["tile"]), "tiles[0]: must be a mapping"),
    (world_with(objects=[{"id": "h", "kind": "blue", "shape": "box", "center": [0, 0], "size": [1, 1],
                          "height": 1}]), "objects[0] (id 'h'): field 'kind': must be one of red, green"),
    (world_with(obstacles=[{"id": "p", "shape": "cone", "center": [0, 0], "height": 1}]),
     "obstacles[0] (id 'p'): field 'shape': must be one of box, cylinder"),
    (world_with(obstacles=[{"id": "p", "shape": "box", "center": [0, 0], "radius": 1, "height": 1}]),
     "field 'radius': a box takes 'size', not 'radius'"),
    (world_with(walls=[{"center": [0, 0], "size": [1, 0.1], "color": [2, 0, 0]}]),
     "field 'color': every value must lie in [0, 1]"),
    ("just text", "top level: must be a mapping"),
])
def test_wrong_type_is_named(data, expected):
    assert expected in error_of(data)


@pytest.mark.parametrize("data, expected", [
    (world_with(walls=[{"center": [0, 0], "size": [1, 0.0]}]),
     "walls[0]: field 'size': every value must be positive"),
    (world_with(tiles=[{"center": [0, 0], "size": [-0.5, 0.5]}]), "tiles[0]: field 'size'"),
    (world_with(obstacles=[{"id": "c", "shape": "cylinder", "center": [0, 0], "radius": -0.1, "height": 1}]),
     "obstacles[0] (id 'c'): field 'radius': must be positive, got -0.1"),
    (world_with(obstacles=[{"id": "c", "shape": "cylinder", "center": [0, 0], "radius": 0.1, "height": 0}]),
     "field 'height': must be positive"),
])
def test_non_positive_size_is_named(data, expected):
    assert expected in error_of(data)


def test_duplicate_id_across_obstacles_and_objects_is_named():
    obstacle = {"id": "box", "shape": "box", "center": [3, 3], "size": [0.2, 0.2], "height": 0.5}
    message = error_of(world_with(obstacles=[obstacle]))
    assert "objects[0] (id 'box'): field 'id': duplicate id 'box' (first used by obstacles[0]" in message


def test_errors_name_the_file(tmp_path):
    path = tmp_path / "broken.yaml"
    data = world_with(tiles=[{"center": [0, 0], "size": [0.5, 0.5], "yaw": "north"}])
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(WorldError, match=r"broken\.yaml: tiles\[0\]: field 'yaw'"):
        load_world(path)


def test_unreadable_and_malformed_files_name_the_file(tmp_path):
    with pytest.raises(WorldError, match="missing.yaml: cannot read world file"):
        load_world(tmp_path / "missing.yaml")
    bad = tmp_path / "syntax.yaml"
    bad.write_text("name: [unclosed\n")
    with pytest.raises(WorldError, match="syntax.yaml: not valid YAML"):
        load_world(bad)


def test_resolves_bare_name_and_path(tmp_path):
    assert resolve_world_path("comp4034_training") == TRAINING
    assert open_world(str(TRAINING)).name == "comp4034_training"
    own = tmp_path / "mine.yaml"
    own.write_text(yaml.safe_dump(world_with(name="mine")))
    assert resolve_world_path("mine", [tmp_path]) == own
    assert resolve_world_path(str(own)) == own


def test_world_path_environment_is_searched_first(tmp_path, monkeypatch):
    own = tmp_path / "comp4034_training.yaml"
    own.write_text(yaml.safe_dump(world_with(name="comp4034_training")))
    monkeypatch.setenv("MINITASK5_WORLD_PATH", str(tmp_path))
    assert resolve_world_path("comp4034_training") == own


def test_unknown_name_lists_known_worlds(tmp_path):
    with pytest.raises(WorldError, match=r"nowhere: no such world \(known: comp4034_training"):
        resolve_world_path("nowhere")
    with pytest.raises(WorldError, match="no such world file"):
        resolve_world_path(str(tmp_path / "absent.yaml"))
    assert "comp4034_training" in available_worlds()
