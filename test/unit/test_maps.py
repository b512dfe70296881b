"""Rasterising worlds and map_server files."""
import numpy as np
import pytest

from minitask5.common.geometry import Circle, points_in_footprint, rectangle
from minitask5.maps import FREE, OCCUPIED, UNKNOWN, MapFileError, load_map, rasterize_world, save_map
from minitask5.world import open_world, parse_world

ROOM = {
    "name": "room",
    "robot": {"pose": [0.0, 0.0, 0.0]},
    "walls": [
        {"center": [0.0, 2.0], "size": [4.2, 0.1]},
        {"center": [0.0, -2.0], "size": [4.2, 0.1]},
        {"center": [2.0, 0.0], "size": [4.2, 0.1], "yaw": 1.5708},
        {"center": [-2.0, 0.0], "size": [4.2, 0.1], "yaw": 1.5708},
    ],
    "obstacles": [
        {"id": "low_block", "shape": "box", "center": [1.0, 1.0], "size": [0.3, 0.3], "height": 0.05},
        {"id": "pillar", "shape": "cylinder", "center": [-1.0, -1.0], "radius": 0.2, "height": 1.0},
    ],
}


def test_point_tests_for_rotated_rectangles_and_circles():
    diamond = rectangle((0.0, 0.0), (1.0, 1.0), np.pi / 4)
    points = np.array([[0.0, 0.0], [0.69, 0.0], [0.72, 0.0], [0.4, 0.4]])
    assert points_in_footprint(points, diamond).tolist() == [True, True, False, False]
    assert points_in_footprint(points, Circle((0.7, 0.0), 0.05)).tolist() == [False, True, True, False]


def test_room_is_closed_free_inside_unknown_outside():
    grid = rasterize_world(parse_world(ROOM), resolution=0.05)
    assert grid.value_at(0.0, 0.0) == FREE
    assert grid.value_at(0.0, 2.0) == OCCUPIED and grid.value_at(2.0, 0.5) == OCCUPIED
    assert grid.value_at(0.0, 2.3) == UNKNOWN  # outside the walls: never seen
    assert grid.value_at(-1.0, -1.0) == OCCUPIED  # pillar taller than the scan plane
    assert grid.value_at(1.0, 1.0) == FREE  # block below the scan plane is invisible to the laser
    inside = (grid.data == FREE).sum() * grid.resolution ** 2
    assert 14.0 < inside < 15.5  # 3.9 m x 3.9 m minus the pillar, less wall-touching cells


def test_thin_walls_survive_coarse_cells():
    grid = rasterize_world(parse_world(ROOM), resolution=0.5)
    row, col = grid.cell_of(0.0, 2.0)
    assert grid.data[row, col] == OCCUPIED
    assert grid.value_at(0.0, 0.0) == FREE


def test_map_server_round_trip(tmp_path):
    grid = rasterize_world(parse_world(ROOM), resolution=0.05)
    yaml_path = save_map(grid, tmp_path, "room")
    assert (tmp_path / "room.pgm").read_bytes().startswith(b"P5\n")
    loaded = load_map(yaml_path)
    assert loaded.resolution == pytest.approx(0.05)
    assert loaded.origin == pytest.approx(grid.origin)
    np.testing.assert_array_equal(loaded.data, grid.data)


def test_training_world_map_has_the_arena_free():
    grid = rasterize_world(open_world("comp4034_training"))
    free_m2 = (grid.data == FREE).sum() * grid.resolution ** 2
    assert 60.0 < free_m2 < 80.0
    assert grid.value_at(-1.5, 4.2) == FREE
    assert grid.value_at(1.026, -0.236) == OCCUPIED  # fire hydrant


def test_bad_map_files_name_the_field(tmp_path):
    (tmp_path / "a.yaml").write_text("image: a.pgm\norigin: [0, 0, 0]\n")
    with pytest.raises(MapFileError, match="a.yaml: field 'resolution': missing"):
        load_map(tmp_path / "a.yaml")
    (tmp_path / "b.yaml").write_text("image: nothere.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n")
    with pytest.raises(MapFileError, match="b.yaml: field 'image': cannot read image"):
        load_map(tmp_path / "b.yaml")
    (tmp_path / "c.yaml").write_text("image: c.pgm\nresolution: fine\norigin: [0, 0, 0]\n")
    with pytest.raises(MapFileError, match="c.yaml: field 'resolution': wrong type str"):
        load_map(tmp_path / "c.yaml")
    with pytest.raises(MapFileError, match="d.yaml: cannot read map file"):
        load_map(tmp_path / "d.yaml")
