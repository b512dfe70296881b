"""Object localisation, object memory and tile projection, on simulated camera + laser data."""
import math

import numpy as np
import pytest

from minitask5.common.gridgeom import GridGeometry
from minitask5.perception.blobs import DEFAULT_CLASSES, class_mask, detect_blobs
from minitask5.perception.camera_model import CameraPose, Intrinsics
from minitask5.perception.localise import Sighting, localise
from minitask5.perception.objects import MemoryConfig, ObjectMemory
from minitask5.perception.tiles import KeepoutLayer, TileConfig, ranges_by_bearing, tile_points
from minitask5.robot import WAFFLE
from minitask5.scan import classify_scan, transform_points
from minitask5.sim.simulator import SimConfig, Simulator
from minitask5.world import open_world, parse_world


def view(world, x, y, yaw, seed=0):
    """Camera image, intrinsics, camera pose and laser hits (map) of a waffle at (x, y, yaw)."""
    sim = Simulator(world, SimConfig(seed=seed))
    sim.body.x, sim.body.y, sim.body.yaw = x, y, yaw
    image = sim.image()
    cfg = sim.config.laser
    scan = classify_scan(sim.scan(), cfg.angle_min, cfg.angle_increment, cfg.range_min, cfg.range_max)
    hits = transform_points(scan.hits, *sim.sensor_pose(WAFFLE.scan_xyz))
    cx, cy, cyaw = sim.sensor_pose(WAFFLE.camera_xyz)
    intrinsics = Intrinsics.from_fov(sim.config.camera.width, sim.config.camera.height, sim.config.camera.hfov)
    return image, intrinsics, CameraPose(cx, cy, cyaw, WAFFLE.camera_height), hits


HYDRANT = {"id": "h", "kind": "red", "shape": "cylinder", "center": [2.0, 0.4], "radius": 0.15, "height": 0.7}
BOX = {"id": "g", "kind": "green", "shape": "box", "center": [2.5, -0.8], "size": [0.5, 0.5], "height": 1.0}


def open_world_with(objects=(), obstacles=(), tiles=()):
    return parse_world({"name": "t", "robot": {"pose": [0, 0, 0]}, "objects": list(objects),
                        "obstacles": list(obstacles), "tiles": list(tiles)})


@pytest.mark.parametrize("pose", [(0.0, 0.0, 0.0), (0.5, -0.5, 0.4), (-0.5, 0.8, -0.3)])
def test_objects_at_known_poses_are_localised_within_a_tenth_of_a_metre(pose):
    world = open_world_with([HYDRANT, BOX])
    image, intrinsics, camera, hits = view(world, *pose)
    blobs = detect_blobs(image)
    found = {b.cls: localise(b, intrinsics, camera, hits) for b in blobs}
    assert set(found) == {"red", "green"}
    for obj in world.objects:
        sighting = found[obj.kind]
        assert sighting.method == "laser"
        error = math.hypot(sighting.x - obj.center[0], sighting.y - obj.center[1])
        assert error < (0.1 if obj.shape == "cylinder" else 0.2), (obj.id, error)  # a box's face is 0.25 m deep


def test_without_laser_hits_the_floor_contact_gives_the_range():
    world = open_world_with([HYDRANT])
    image, intrinsics, camera, _ = view(world, 0.0, 0.0, 0.0)
    blob = detect_blobs(image)[0]
    sighting = localise(blob, intrinsics, camera, np.zeros((0, 2)))
    assert sighting.method == "floor"
    assert math.hypot(sighting.x - 2.0, sighting.y - 0.4) < 0.2


def test_memory_associates_refines_and_numbers_per_class():
    found = []
    memory = ObjectMemory(MemoryConfig(association_radius=0.5, min_sightings=2), on_found=found.append)
    memory.add(Sighting("green", 1.0, 1.0, 2.0, 0.0, "laser"), now=1.0)
    assert found == []
    memory.add(Sighting("green", 1.1, 1.0, 1.0, 0.0, "laser"), now=2.0)  # nearer: weighs 4x
    assert len(found) == 1 and found[0].label == "green object 1"
    assert found[0].x == pytest.approx((1.0 * 0.25 + 1.1 * 1.0) / 1.25)
    memory.add(Sighting("red", 1.0, 1.0, 1.0, 0.0, "laser"), now=3.0)  # same place, other class
    memory.add(Sighting("green", 3.0, 1.0, 1.0, 0.0, "laser"), now=4.0)
    memory.add(Sighting("green", 3.0, 1.1, 1.0, 0.0, "laser"), now=5.0)
    assert [o.label for o in memory.found()] == ["green object 1", "green object 2"]
    assert memory.nearest("red", 1.2, 1.0, 0.5) is not None and memory.nearest("red", 2.0, 1.0, 0.5) is None


def blue_mask(image):
    return class_mask(__import__("cv2").cvtColor(image, __import__("cv2").COLOR_RGB2HSV), DEFAULT_CLASSES["blue"]) > 0


def test_a_tile_projects_onto_its_true_cells_within_one_cell():
    tile = {"center": [1.2, 0.1], "size": [0.5, 0.5]}
    world = open_world_with(tiles=[tile])
    image, intrinsics, camera, hits = view(world, 0.0, 0.0, 0.0)
    points = tile_points(blue_mask(image), intrinsics, camera, ranges_by_bearing(hits, camera),
                         TileConfig(pixel_step=1))
    assert len(points) > 100
    assert np.all(np.abs(points[:, 0] - 1.2) <= 0.25 + 0.05) and np.all(np.abs(points[:, 1] - 0.1) <= 0.25 + 0.05)
    geometry = GridGeometry(0.05, -1.0, -2.0, 80, 80)
    layer = KeepoutLayer(geometry, TileConfig(min_hits=1))
    layer.add(points)
    rows, cols = np.nonzero(layer.mask())
    centres = geometry.centers_of(rows, cols)
    # the marked cells cover the visible tile: its near edge and sides are within a cell of the truth
    assert centres[:, 0].min() == pytest.approx(0.95, abs=0.05)
    assert centres[:, 1].min() == pytest.approx(-0.15, abs=0.05)
    assert centres[:, 1].max() == pytest.approx(0.35, abs=0.05)
    assert layer.to_int8().max() == 100


def test_a_tile_whose_corner_was_marked_less_is_kept_out_whole_but_two_tiles_in_an_l_are_not_joined():
    """hard_11 seed 3: a tile's corner, seen at a glancing angle, stayed 0.1 m short of marks; turning on the spot
    beside it, the body's rear corner swept over the tile."""
    geometry = GridGeometry(0.05, 0.0, 0.0, 40, 40)
    layer = KeepoutLayer(geometry, TileConfig(min_hits=1))
    rows, cols = np.mgrid[0:40, 0:40]
    centres = geometry.centers_of(rows.ravel(), cols.ravel())
    square = (np.abs(centres[:, 0] - 0.8) < 0.25) & (np.abs(centres[:, 1] - 0.8) < 0.25)
    notched = square & ~((centres[:, 0] < 0.65) & (centres[:, 1] < 0.65))  # its south-west corner unmarked
    layer.add(centres[notched])
    assert np.array_equal(layer.mask().ravel(), square)  # the whole tile, and nothing beyond it
    yawed = KeepoutLayer(geometry, TileConfig(min_hits=1))
    c, s = math.cos(0.5), math.sin(0.5)
    dx, dy = centres[:, 0] - 1.0, centres[:, 1] - 1.0
    along, across = c * dx + s * dy, -s * dx + c * dy
    turned = (np.abs(along) < 0.3) & (np.abs(across) < 0.3)
    marked = turned & ~((along < -0.12) & (across < -0.12))
    yawed.add(centres[marked])
    filled = yawed.mask().ravel()
    assert marked[turned].mean() < 0.93 and filled[turned].mean() > 0.95  # a yawed tile's corner filled too
    assert not filled[(np.abs(along) > 0.35) | (np.abs(across) > 0.35)].any()
    two = KeepoutLayer(geometry, TileConfig(min_hits=1))
    l_shape = ((centres[:, 0] < 0.5) & (centres[:, 1] < 1.5)) | ((centres[:, 0] < 1.5) & (centres[:, 1] < 0.5))
    two.add(centres[l_shape])
    assert np.array_equal(two.mask().ravel(), l_shape)  # not filled to a 1.5 m square


def test_a_tile_against_a_wall_is_placed_up_to_a_few_centimetres_from_the_wall():
    """hard_11 seed 3: a tile whose edge lay 0.02 m from a wall's face kept a 0.1 m strip in front of the wall
    unplaced (floor points had to lie 0.15 m nearer than the laser's hit), and the body turned onto it."""
    wall = {"center": [1.775, 0.0], "size": [0.15, 3.0]}  # its face at x = 1.7 m
    tile = {"center": [1.43, 0.1], "size": [0.5, 0.5]}  # x 1.18-1.68: 0.02 m short of the face
    world = parse_world({"name": "t", "robot": {"pose": [0, 0, 0]}, "walls": [wall], "tiles": [tile]})
    image, intrinsics, camera, hits = view(world, 0.4, 0.1, 0.0)
    points = tile_points(blue_mask(image), intrinsics, camera, ranges_by_bearing(hits, camera))
    assert len(points) > 50 and np.all(points[:, 0] <= 1.68 + 0.05)
    assert points[:, 0].max() >= 1.6  # within 0.1 m of the wall's face (1.55 m with the old 0.15 m margin)


def test_the_blue_postbox_standing_up_is_not_a_tile():
    postbox = {"id": "postbox", "shape": "box", "center": [1.5, 0.0], "size": [0.45, 0.45], "height": 1.2,
               "color": [0.1, 0.2, 0.6]}
    world = open_world_with(obstacles=[postbox])
    image, intrinsics, camera, hits = view(world, 0.0, 0.0, 0.0)
    mask = blue_mask(image)
    assert mask.sum() > 1000  # the postbox is blue in the image
    points = tile_points(mask, intrinsics, camera, ranges_by_bearing(hits, camera))
    assert len(points) == 0


def test_training_world_tiles_and_postbox_from_a_real_view():
    world = open_world("comp4034_training")
    image, intrinsics, camera, hits = view(world, 0.9, 1.35, -1.45)
    points = tile_points(blue_mask(image), intrinsics, camera, ranges_by_bearing(hits, camera))
    assert len(points) > 20
    inside_a_tile = np.zeros(len(points), bool)
    for t in world.tiles:
        inside_a_tile |= (np.abs(points[:, 0] - t.center[0]) <= 0.3) & (np.abs(points[:, 1] - t.center[1]) <= 0.3)
    assert inside_a_tile.all()


def test_the_postbox_cut_by_the_image_edge_where_the_laser_has_a_gap_is_not_a_tile():
    # from here the postbox's corner sits at the left image edge and the laser has no return along
    # the bearings of its lowest pixels: only the region test (it reaches the horizon) rejects them
    world = open_world("comp4034_training")
    image, intrinsics, camera, hits = view(world, 4.68, 1.3, -0.44)
    mask = blue_mask(image)
    assert mask[:, :30].sum() > 1000
    assert len(tile_points(mask, intrinsics, camera, ranges_by_bearing(hits, camera))) == 0


def test_a_candidate_that_ends_up_beside_a_found_object_of_its_class_is_merged_not_announced():
    announced = []
    memory = ObjectMemory(MemoryConfig(association_radius=0.6, min_sightings=3), on_found=announced.append)
    for _ in range(3):
        memory.add(Sighting("green", 6.0, 5.15, 1.0, 0.0, "laser"), 0.0)  # seen near: green 1
    for x in (6.75, 6.55, 6.5):  # from afar and another side: estimates drift toward it, 0.5-0.75 m off
        memory.add(Sighting("green", x, 4.9, 3.2, 0.0, "laser"), 10.0)
    assert [o.label for o in announced] == ["green object 1"] and len(memory.objects) == 1
    assert memory.objects[0].x == pytest.approx(6.0, abs=0.1)  # the near sightings still dominate
    for _ in range(3):
        memory.add(Sighting("green", 8.0, 5.0, 1.0, 0.0, "laser"), 20.0)  # a second box 2 m away
    assert [o.label for o in announced] == ["green object 1", "green object 2"]


def test_two_sightings_of_one_image_seen_apart_are_two_objects_however_near():
    announced = []
    memory = ObjectMemory(MemoryConfig(association_radius=0.6, min_sightings=3, merge_radius=1.0),
                          on_found=announced.append)
    for frame in range(3):  # hydrant A alone: red 1
        memory.add(Sighting("red", 2.0, 0.0, 1.2, 0.0, "laser"), 0.1 * frame, frame)
    for frame in range(3, 6):  # then A and B, 0.95 m apart, seen apart in each image: B is within merge_radius of A
        a, b = Sighting("red", 2.0, 0.0, 2.0, -0.2, "laser"), Sighting("red", 2.0, 0.95, 2.0, 0.3, "laser")
        memory.add(a, 0.1 * frame, frame, apart_from=[b])
        memory.add(b, 0.1 * frame, frame, apart_from=[a])
    assert [o.label for o in announced] == ["red object 1", "red object 2"]
    assert (announced[0].x, announced[0].y) == pytest.approx((2.0, 0.0)) and announced[1].y == pytest.approx(0.95)
    # a box in two pieces (a hydrant in front hides its middle): not seen apart, one box
    for frame in range(6, 9):
        memory.add(Sighting("green", 2.8, 2.0, 3.5, 0.0, "floor"), 0.1 * frame, frame)
        memory.add(Sighting("green", 3.4, 2.0, 3.7, 0.0, "floor"), 0.1 * frame, frame)
    assert [o.label for o in announced][2:] == ["green object 1"] and len(memory.objects) == 3


def test_objects_seen_apart_stay_apart_when_one_merges_into_a_third():
    memory = ObjectMemory(MemoryConfig(association_radius=0.6, min_sightings=2, merge_radius=1.0))
    for frame in (0, 1):
        memory.add(Sighting("red", 0.0, 0.0, 1.0, 0.0, "laser"), 0.0, frame)  # red 1
    near, far = Sighting("red", 0.7, 0.0, 1.0, 0.0, "laser"), Sighting("red", 1.6, 0.0, 1.0, 0.0, "laser")
    memory.add(near, 1.0, 2, apart_from=[far])  # a candidate near red 1 ...
    memory.add(far, 1.0, 2, apart_from=[near])  # ... seen apart from another one
    memory.add(Sighting("red", 0.75, 0.0, 1.0, 0.0, "laser"), 1.1, None)  # confirmed: merged into red 1
    assert len(memory.objects) == 2
    first, other = memory.objects
    assert first.number == 1 and other.uid in first.apart and first.uid in other.apart
    memory.add(Sighting("red", 1.1, 0.0, 1.0, 0.0, "laser"), 2.0, None)  # the other is confirmed beside red 1
    assert [o.number for o in memory.found()] == [1, 2]


@pytest.mark.parametrize("scene, apart", [("two hydrants side by side", True), ("a box behind a hydrant", False)])
def test_blobs_of_one_class_are_seen_apart_only_with_what_is_behind_them_between_them(scene, apart):
    from minitask5.perception.localise import seen_apart

    if apart:  # 0.95 m apart, 2 m ahead: the floor and the far wall show between them
        objects = [dict(HYDRANT, id="a", center=[2.0, -0.45]), dict(HYDRANT, id="b", center=[2.0, 0.5])]
        pose = (0.0, 0.0, 0.0)
    else:  # passages_6's start: the hydrant hides the box's middle, a sliver shows on each side
        objects = [dict(HYDRANT, center=[2.366, 4.555]),
                   dict(BOX, center=[3.069, 3.36], yaw=0.729)]
        pose = (1.184, 6.613, -0.717)
    image, intrinsics, camera, hits = view(open_world_with(objects), *pose)
    cls = "red" if apart else "green"
    pairs = [(b, localise(b, intrinsics, camera, hits)) for b in detect_blobs(image) if b.cls == cls]
    assert len(pairs) == 2 and all(s is not None for _, s in pairs)
    distance = math.hypot(pairs[0][1].x - pairs[1][1].x, pairs[0][1].y - pairs[1][1].y)
    assert distance > 0.5  # the box's two slivers are placed as far apart as the hydrants
    assert seen_apart(pairs[0], pairs[1], intrinsics, ranges_by_bearing(hits, camera), 0.4) is apart


def test_a_frames_mean_brightness_is_numpys_mean_of_every_fourth_pixel():
    from minitask5.perception.frames import mean_brightness

    rng = np.random.default_rng(3)
    full = rng.integers(0, 256, (480, 640, 3), dtype=np.uint8)
    for pixels in (full, full[:240, :320].copy(), full[:241, :322].copy(), full[:, ::-1], full[:, :, :1].copy(),
                   np.full((480, 640, 3), 255, dtype=np.uint8)):
        assert mean_brightness(pixels) == float(pixels[::4, ::4].mean())


def test_frames_repeated_after_the_camera_moved_are_frozen_and_dim_ones_dark():
    from minitask5.perception.frames import DARK, FRESH, FROZEN, REPEAT, FrameCheck
    from minitask5.perception.camera_model import CameraPose

    rng = np.random.default_rng(0)
    first, second = (rng.integers(60, 200, (48, 64, 3), dtype=np.uint8) for _ in range(2))
    check = FrameCheck()
    here, there, turned = CameraPose(0, 0, 0, 0.1), CameraPose(0.2, 0, 0, 0.1), CameraPose(0, 0, 0.3, 0.1)
    assert check.check(first, here) == FRESH
    assert check.check(first.copy(), here) == REPEAT  # a still robot may see the same picture: nothing new
    assert check.check(first.copy(), there) == FROZEN  # moved, same picture: the camera is stuck
    check.reanchor(there)
    assert check.check(first.copy(), there) == REPEAT  # taken as seen from here (a plain view must not hold it)
    assert check.check(second, there) == FRESH
    assert check.check(second.copy(), turned) == FROZEN
    assert check.check((first * 0.1).astype(np.uint8), turned) == DARK
