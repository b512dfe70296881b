"""Occupancy grid, frontiers and camera coverage."""
import math

import cv2
import numpy as np
import pytest

from minitask5.common.gridgeom import GridGeometry
from minitask5.mapping.blacklist import Blacklist
from minitask5.mapping.coverage import CoverageConfig, CoverageLayer
from minitask5.mapping.frontiers import FrontierConfig, find_frontiers, frontier_mask
from minitask5.mapping.occupancy import GridConfig, OccupancyGrid
from minitask5.maps import rasterize_world
from minitask5.scan import classify_scan
from minitask5.sim.laser import Laser, LaserConfig
from minitask5.sim.scene import build_scene
from minitask5.world import parse_world

SQUARE = parse_world({"name": "square", "robot": {"pose": [0, 0, 0]}, "walls": [
    {"center": [0, 1.55], "size": [3.2, 0.1]}, {"center": [0, -1.55], "size": [3.2, 0.1]},
    {"center": [1.55, 0], "size": [3.2, 0.1], "yaw": math.pi / 2},
    {"center": [-1.55, 0], "size": [3.2, 0.1], "yaw": math.pi / 2}]})  # inner faces at +-1.5 m


def square_scan(x=0.0, y=0.0, noise=0.0, beams=360):
    laser = Laser(build_scene(SQUARE), LaserConfig(beams=beams, noise_std=noise))
    ranges = laser.scan(x, y, 0.0, np.random.default_rng(0))
    return ranges, laser.config


def classify(ranges, cfg):
    return classify_scan(ranges, cfg.angle_min, cfg.angle_increment, cfg.range_min, cfg.range_max)


def test_scan_in_a_square_room_puts_walls_where_they_are():
    grid = OccupancyGrid(GridConfig(resolution=0.05, initial_extent=(-2, -2, 2, 2)))
    ranges, cfg = square_scan()
    for _ in range(3):
        grid.update((0.0, 0.0, 0.0), classify(ranges, cfg))
    occupied = grid.occupied()
    g = grid.geometry
    for x, y in ((1.5, 0.0), (-1.5, 0.7), (0.3, 1.5), (-0.9, -1.5)):
        r, c = g.cell_of(x + 0.01 * np.sign(x) if abs(x) == 1.5 else x, y + 0.01 * np.sign(y) if abs(y) == 1.5 else y)
        assert occupied[r - 1:r + 2, c - 1:c + 2].any(), (x, y)
    assert grid.free()[g.cell_of(0.5, 0.5)] and grid.free()[g.cell_of(-1.2, -1.2)]
    assert not grid.occupied()[g.cell_of(0.0, 0.0)]
    assert grid.unknown()[g.cell_of(1.8, 1.8)]  # behind the corner walls
    rows, cols = np.nonzero(occupied)
    points = g.centers_of(rows, cols)
    assert np.all(np.abs(np.max(np.abs(points), axis=1) - 1.5) < 0.1)  # every occupied cell is on a wall


def test_beam_readings_follow_the_laserscan_spec():
    grid = OccupancyGrid(GridConfig(initial_extent=(-4, -4, 4, 4), fixed_extent=True, max_free_range=3.0))
    ranges = np.full(16, np.nan, dtype=float)  # beams every 22.5 degrees; NaN carries nothing
    ranges[0] = 1.0  # hit at (1, 0)
    ranges[3:6] = np.inf  # no return, three in a row: free to 3 m around +y
    ranges[8] = 0.0  # below range_min: ignored
    ranges[12] = 7.0  # beyond range_max: ignored
    scan = classify_scan(ranges, 0.0, math.pi / 8, 0.12, 3.5)
    assert scan.hits.shape == (1, 2)
    assert np.allclose(scan.no_return_angles, [3 * math.pi / 8, math.pi / 2, 5 * math.pi / 8])
    for _ in range(3):  # one miss is not yet confidence (p 0.40); three are (p 0.23)
        grid.update((0.0, 0.0, 0.0), scan)
    g = grid.geometry
    assert grid.occupied()[g.cell_of(1.01, 0.0)]
    assert grid.free()[g.cell_of(0.0, 2.9)] and grid.unknown()[g.cell_of(0.0, 3.2)]
    assert grid.unknown()[g.cell_of(-1.0, 0.0)] and grid.unknown()[g.cell_of(0.0, -1.0)]
    data = grid.to_int8()
    assert data[g.cell_of(1.01, 0.0)] > 65 and 0 <= data[g.cell_of(0.0, 1.0)] < 35
    assert data[g.cell_of(-1.0, 0.0)] == -1 and data.dtype == np.int8


def test_one_update_touches_the_cells_a_sampled_ray_trace_crosses():
    """The OpenCV line tracing against gridgeom.ray_cells (independent: samples each beam at a third of a cell)."""
    from minitask5.common.gridgeom import ray_cells
    from minitask5.world import open_world
    from minitask5.sim.laser import LaserConfig as Cfg

    laser = Laser(build_scene(open_world("comp4034_training")), Cfg(beams=360))
    rng = np.random.default_rng(3)
    for pose in ((5.0, -1.0, 0.3), (1.0, 1.2, 2.0), (3.3, 0.4, -1.0)):
        ranges = laser.scan(*pose, rng)
        scan = classify(ranges, laser.config)
        grid = OccupancyGrid(GridConfig(initial_extent=(-3, -5, 7, 5), fixed_extent=True))
        grid.update(pose, scan)
        g = grid.geometry
        hits = np.stack([pose[0] + scan.hit_ranges * np.cos(scan.hit_angles + pose[2]),
                         pose[1] + scan.hit_ranges * np.sin(scan.hit_angles + pose[2])], axis=1)
        angles = scan.no_return_angles + pose[2]
        opens = pose[:2] + grid.config.max_free_range * np.stack([np.cos(angles), np.sin(angles)], axis=1)
        expected = np.zeros(g.shape, bool)
        expected[ray_cells(g, np.array(pose[:2]), np.concatenate([hits, opens]))] = True
        expected[g.cells_of(np.concatenate([hits, opens]))] = True
        hit_cells = np.zeros(g.shape, bool)
        hit_cells[g.cells_of(hits)] = True
        assert np.array_equal(grid.log_odds > 0, hit_cells)  # exactly the hit cells went up
        touched = grid.observed
        # OpenCV's 4-connected line picks one of the two cells at each diagonal step, the sampled trace
        # both or either: the two agree to one cell everywhere and in number to a few percent
        near = np.ones((3, 3), np.uint8)
        assert not (touched & ~cv2.dilate(expected.astype(np.uint8), near).astype(bool)).any()
        assert not (expected & ~cv2.dilate(touched.astype(np.uint8), near).astype(bool)).any()
        assert abs(int(touched.sum()) - int(expected.sum())) <= 0.05 * expected.sum()


def test_a_fixed_grid_cuts_beams_at_its_edge():
    grid = OccupancyGrid(GridConfig(initial_extent=(0, 0, 2, 2), fixed_extent=True))
    scan = classify_scan(np.array([3.0, 1.0, np.inf]), 0.0, math.pi / 2, 0.1, 3.5)  # east 3 m, north 1 m
    grid.update((1.0, 0.5, 0.0), scan)
    g = grid.geometry
    assert grid.geometry.width == 40  # did not grow
    assert grid.free()[g.cell_of(1.95, 0.5)] or grid.observed[g.cell_of(1.95, 0.5)]  # east beam cut at the edge
    assert grid.log_odds[g.cell_of(1.0, 1.51)] > 0  # the north hit, inside
    assert (grid.log_odds > 0).sum() == 1  # the east hit lies outside and is dropped


def test_grid_grows_to_hold_what_the_scan_reaches_and_keeps_its_contents():
    grid = OccupancyGrid(GridConfig(initial_extent=(-1, -1, 1, 1), grow_step=1.0))
    ranges, cfg = square_scan()
    grid.update((0.0, 0.0, 0.0), classify(ranges, cfg))
    first = grid.geometry
    assert first.origin_x <= -1.6 and first.origin_x + first.width * first.resolution >= 1.6
    assert first.width == pytest.approx(4.0 / 0.05)  # grown by whole steps
    grid.update((0.0, 0.0, 0.0), classify(ranges, cfg))
    assert grid.geometry.same_as(first)
    assert grid.occupied()[first.cell_of(1.51, 0.0)]


def test_seeding_from_a_prebuilt_map():
    prebuilt = rasterize_world(SQUARE, 0.05)
    grid = OccupancyGrid(GridConfig(initial_extent=(-1, -1, 1, 1)))
    grid.seed(prebuilt)
    g = grid.geometry
    assert grid.occupied()[g.cell_of(1.52, 0.0)] and grid.free()[g.cell_of(0.0, 0.0)]
    assert grid.unknown()[g.cell_of(1.9, 1.9)] or not g.inside(*map(np.array, g.cell_of(1.9, 1.9)))


def half_explored_room():
    geometry = GridGeometry(0.1, 0.0, 0.0, 40, 20)  # 4 m x 2 m
    free = np.zeros((20, 40), bool)
    unknown = np.ones((20, 40), bool)
    free[1:19, 1:20] = True  # the west half is mapped
    unknown[:, 0:20] = False
    unknown[0, :] = unknown[19, :] = False  # walls north and south are known
    return geometry, free, unknown


def test_frontiers_of_a_half_explored_room():
    geometry, free, unknown = half_explored_room()
    mask = frontier_mask(free, unknown)
    assert np.array_equal(np.nonzero(mask.any(axis=0))[0], [19])  # the column next to the unknown half
    frontiers = find_frontiers(free, unknown, geometry, robot=(0.5, 1.0))
    assert len(frontiers) == 1
    f = frontiers[0]
    assert f.cells == 18 and f.size == pytest.approx(1.8)
    assert f.centroid == pytest.approx((1.95, 1.0), abs=0.06)
    assert f.goal == pytest.approx((1.95, 1.0), abs=0.1)
    assert f.gain > 0


def test_frontier_min_size_blacklist_and_reachability():
    geometry, free, unknown = half_explored_room()
    assert find_frontiers(free, unknown, geometry, (0.5, 1.0), FrontierConfig(min_size=2.0)) == []
    assert find_frontiers(free, unknown, geometry, (0.5, 1.0), blacklist=Blacklist(((1.9, 1.05),))) == []
    assert len(find_frontiers(free, unknown, geometry, (0.5, 1.0), blacklist=Blacklist(((0.5, 0.5),)))) == 1
    blocked = np.full(free.shape, np.inf)
    assert find_frontiers(free, unknown, geometry, (0.5, 1.0), path_costs=blocked) == []
    with pytest.raises(ValueError, match="scoring must be one of"):
        find_frontiers(free, unknown, geometry, (0.5, 1.0), FrontierConfig(scoring="random"))


def test_scorings_rank_a_near_small_and_a_far_large_frontier_differently():
    geometry = GridGeometry(0.1, 0.0, 0.0, 100, 30)
    free = np.zeros((30, 100), bool)
    unknown = np.zeros((30, 100), bool)
    free[:, 0:95] = True
    unknown[:, 95:] = True  # a 3 m frontier 9.4 m east
    free[28:30, 10:12], unknown[28:30, 10:12] = False, True  # a small notch right next to the robot
    robot = (1.0, 2.5)
    config = dict(min_size=0.2, min_pocket=0.0)  # the notch is two cells wide: no speck filter here
    nearest = find_frontiers(free, unknown, geometry, robot, FrontierConfig(scoring="nearest", **config))
    assert len(nearest) == 2 and nearest[0].centroid[0] < 2.0
    lite = find_frontiers(free, unknown, geometry, robot,
                          FrontierConfig(scoring="explore_lite", potential_scale=0.1, gain_scale=1.0, **config))
    assert lite[0].centroid[0] > 9.0  # size wins when distance weighs little
    lite_default = find_frontiers(free, unknown, geometry, robot, FrontierConfig(scoring="explore_lite", **config))
    assert lite_default[0].centroid[0] < 2.0  # explore_lite's shipped weights (3, 1): distance wins
    from minitask5.common.gridgraph import cost_wave

    costs = cost_wave(np.where(free, 1.0, np.inf), 0.1, geometry.cell_of(*robot))
    ours = find_frontiers(free, unknown, geometry, robot, FrontierConfig(**config), path_costs=costs)
    assert ours[0].centroid[0] < 2.0 and ours[0].path_cost < 1.0 and ours[1].path_cost > 8.0


def test_frontier_gain_counts_only_unknown_space_in_line_of_sight():
    from minitask5.mapping.frontiers import visible_unknown_area

    geometry = GridGeometry(0.05, 0.0, 0.0, 120, 120)
    unknown = np.zeros(geometry.shape, bool)
    occupied = np.zeros(geometry.shape, bool)
    unknown[:, 70:] = True  # unknown from x = 3.5 m on
    cell = geometry.cell_of(3.0, 3.0)
    open_view = visible_unknown_area(unknown, occupied, geometry, cell, radius=1.5)
    # the part of a 1.5 m disc beyond a chord 0.5 m from its centre: 1.5^2 (acos(1/3) - (1/3) sqrt(8/9)) = 2.06 m^2
    assert open_view == pytest.approx(2.06, rel=0.1)
    occupied[:, 68] = True  # a mapped wall at x = 3.4 m between the cell and the unknown
    assert visible_unknown_area(unknown, occupied, geometry, cell, radius=1.5) == 0.0
    occupied[55:65, 68] = False  # a 0.5 m gap in it: some of the unknown is in view again
    assert 0.0 < visible_unknown_area(unknown, occupied, geometry, cell, radius=1.5) < open_view


def test_a_frontier_next_to_a_wall_gains_nothing_from_the_unknown_behind_the_wall():
    geometry = GridGeometry(0.05, 0.0, 0.0, 120, 100)  # 6 m x 5 m, rows != cols
    unknown = np.zeros(geometry.shape, bool)
    occupied = np.zeros(geometry.shape, bool)
    occupied[:, 68] = True  # a mapped wall at x = 3.4 m
    unknown[:, 69:] = True  # nothing known behind it
    unknown[20:30, 60:62] = True  # a 0.05 m^2 notch the laser missed on this side, 0.3 m from the wall
    free = ~unknown & ~occupied
    config = FrontierConfig(min_pocket=0.0)
    with_wall = find_frontiers(free, unknown, geometry, (1.0, 2.5), config, occupied=occupied)
    through_wall = find_frontiers(free, unknown, geometry, (1.0, 2.5), config, occupied=np.zeros_like(occupied))
    assert len(with_wall) == 1 and len(through_wall) == 1  # the notch: no free cell touches the far side
    assert with_wall[0].gain < 0.1 < 1.0 < through_wall[0].gain
    assert find_frontiers(free, unknown, geometry, (1.0, 2.5), occupied=occupied) == []  # a pocket under min_pocket
    diagonal_wall = np.zeros(geometry.shape, bool)
    for row in range(100):
        diagonal_wall[row, 68 - row // 4] = True  # a wall whose cells touch only at corners (1 in 4 rows)
    diagonal_unknown = np.zeros(geometry.shape, bool)
    for row in range(100):
        diagonal_unknown[row, 69 - row // 4:] = True
    diagonal_unknown[20:30, 50:52] = True
    free = ~diagonal_unknown & ~diagonal_wall
    behind = find_frontiers(free, diagonal_unknown, geometry, (1.0, 2.5), config, occupied=diagonal_wall)
    assert behind and max(f.gain for f in behind) < 0.1


def test_a_frontier_through_a_narrow_opening_is_kept_however_little_it_sees_and_a_speck_is_not():
    geometry = GridGeometry(0.05, 0.0, 0.0, 160, 100)
    occupied = np.zeros(geometry.shape, bool)
    unknown = np.zeros(geometry.shape, bool)
    occupied[:, 60] = True
    occupied[42:50, 60] = False  # a 0.4 m opening in a wall at x = 3 m
    unknown[:, 61:] = True  # beyond it, unknown to the edge of the grid...
    unknown[42:50, 61:66] = False  # ...but for the 0.25 m the laser saw through the opening
    occupied[41, 61:66] = occupied[50, 61:66] = True  # between the opening's jambs
    unknown[70:75, 20:24] = True  # and a 0.05 m^2 speck the laser missed in the room, ringed by free cells
    free = ~unknown & ~occupied
    frontiers = find_frontiers(free, unknown, geometry, (1.0, 2.5), occupied=occupied)
    assert len(frontiers) == 1 and frontiers[0].centroid[0] > 3.0  # the opening stays a target, the speck does not
    specks = find_frontiers(free, unknown, geometry, (1.0, 2.5), FrontierConfig(min_pocket=0.0), occupied=occupied)
    assert len(specks) == 2


def test_camera_coverage_stops_at_walls_and_respects_range_and_view():
    geometry = GridGeometry(0.05, -2.0, -2.0, 80, 80)
    occupied = np.zeros(geometry.shape, bool)
    occupied[:, geometry.cell_of(1.0, 0.0)[1]] = True  # a wall at x = 1 m
    known = np.ones(geometry.shape, bool)
    layer = CoverageLayer(geometry, CoverageConfig(max_range=1.8))
    assert layer.update(occupied, known, (0.0, 0.0, 0.0)) > 0
    seen = layer.seen
    assert seen[geometry.cell_of(0.5, 0.0)] and seen[geometry.cell_of(1.0, 0.0)]  # the wall's face is seen
    assert not seen[geometry.cell_of(1.3, 0.0)]  # behind the wall
    assert not seen[geometry.cell_of(-0.5, 0.0)]  # behind the camera
    assert not seen[geometry.cell_of(0.3, 0.9)]  # outside the 62-degree view
    assert layer.update(occupied, known, (0.0, 0.0, 0.0)) == 0  # nothing new the second time
    assert 0.0 < layer.fraction_of(known & ~occupied) < 0.3


def test_counts_in_sight_from_many_places_are_those_of_one_place_at_a_time():
    from minitask5.mapping.coverage import cells_in_sight, counts_in_sight

    rng = np.random.default_rng(6)
    geometry = GridGeometry(0.05, -2.0, -1.5, 80, 70)
    offsets = np.linspace(-0.54, 0.54, 24)
    for _ in range(10):
        occupied = rng.random(geometry.shape) < 0.05
        where = rng.random(geometry.shape) < 0.6
        xs, ys = rng.uniform(-2.5, 2.5, 12), rng.uniform(-2.0, 2.0, 12)  # some off the grid
        yaws = rng.uniform(-math.pi, math.pi, 12)
        near = 0.26 / np.cos(offsets)
        counts = counts_in_sight(occupied, geometry, xs, ys, np.stack([yaw + offsets for yaw in yaws]), 2.5, 0.025,
                                 where, near)
        one_by_one = [cells_in_sight(occupied, geometry, float(x), float(y), float(yaw) + offsets, 2.5, 0.025, where,
                                     near).size for x, y, yaw in zip(xs, ys, yaws)]
        assert counts.tolist() == one_by_one and max(one_by_one) > 0


def test_the_floor_checked_for_tiles_stops_short_of_walls_and_at_the_detectors_range():
    from minitask5.mapping.coverage import FloorCheck

    geometry = GridGeometry(0.05, -2.0, -2.0, 80, 80)
    occupied = np.zeros(geometry.shape, bool)
    occupied[:, geometry.cell_of(1.0, 0.0)[1]] = True  # a wall at x = 1 m (its face at 0.95-1.0 m)
    known = np.ones(geometry.shape, bool)
    layer = CoverageLayer(geometry, CoverageConfig(max_range=2.5))
    layer.update(occupied, known, (0.0, 0.0, 0.0), check=FloorCheck(2.0, lambda d: np.full_like(d, 0.1)))
    assert layer.seen[geometry.cell_of(0.93, 0.02)] and not layer.checked[geometry.cell_of(0.93, 0.02)]  # in front
    assert layer.checked[geometry.cell_of(0.6, 0.0)] and layer.checked[geometry.cell_of(0.6, 0.3)]
    assert np.all(layer.checked <= layer.seen)
    open_floor = CoverageLayer(geometry, CoverageConfig(max_range=2.5))
    open_floor.update(np.zeros(geometry.shape, bool), known, (-1.9, 0.0, 0.0),
                      check=FloorCheck(2.0, lambda d: np.zeros_like(d)))
    assert open_floor.seen[geometry.cell_of(0.4, 0.0)] and not open_floor.checked[geometry.cell_of(0.4, 0.0)]
    assert open_floor.checked[geometry.cell_of(-0.1, 0.0)]  # 1.8 m: within the detector's 2 m
    plain = CoverageLayer(geometry)
    plain.update(occupied, known, (0.0, 0.0, 0.0))
    assert np.array_equal(plain.checked, plain.seen)  # without a check, what is seen is checked


def test_floor_nearer_than_the_image_shows_is_not_seen():
    from minitask5.perception.camera_model import Intrinsics, nearest_floor
    from minitask5.robot import WAFFLE

    near = nearest_floor(Intrinsics.from_fov(640, 480, WAFFLE.camera_hfov), WAFFLE.camera_height)
    assert near == pytest.approx(0.259, abs=0.002)  # m: the waffle's camera, 0.117 m up, 24 deg below the axis
    geometry = GridGeometry(0.05, -2.0, -2.0, 80, 80)
    known = np.ones(geometry.shape, bool)
    layer = CoverageLayer(geometry)
    layer.update(np.zeros(geometry.shape, bool), known, (0.0, 0.0, 0.0), min_range=near)
    assert not layer.seen[geometry.cell_of(0.12, 0.0)]  # under the image's bottom edge: a tile there is not seen
    assert layer.seen[geometry.cell_of(0.35, 0.0)] and layer.seen[geometry.cell_of(0.6, 0.3)]
    assert not layer.seen[geometry.cell_of(0.237, 0.129)]  # 0.27 m off at 0.5 rad: the bottom edge lies farther


def test_malformed_scans_are_named_and_good_ones_pass():
    from minitask5.scan import scan_problem

    lds = dict(angle_min=0.0, angle_max=2 * math.pi * 359 / 360, angle_increment=2 * math.pi / 360, range_min=0.12,
               range_max=3.5)
    assert scan_problem(360, **lds) is None
    assert scan_problem(361, **lds) is None  # one beam more: some drivers repeat the first angle
    assert "100 ranges" in scan_problem(100, **lds) and "make 360" in scan_problem(100, **lds)
    assert scan_problem(0, **lds) == "no ranges"
    assert "angle_increment is 0" in scan_problem(360, **dict(lds, angle_increment=0.0))
    assert "angle_max not finite" in scan_problem(360, **dict(lds, angle_max=float("nan")))
    assert "range_min" in scan_problem(360, **dict(lds, range_min=4.0))
    hokuyo = dict(angle_min=-2.2252, angle_max=2.2252, angle_increment=0.006136, range_min=0.02, range_max=5.6)
    assert scan_problem(726, **hokuyo) is None


def test_scans_that_show_nothing_are_named():
    from minitask5.scan import blind_scan, classify_scan

    def verdict(ranges):
        return blind_scan(classify_scan(np.array(ranges, dtype=float), 0.0, 0.1, 0.12, 3.5), len(ranges))

    assert verdict([np.inf] * 10) == "all 10 ranges are no return (+inf, or 0.0 read as no return)"
    assert verdict([0.0] * 5 + [np.nan] * 5).startswith("none of the 10 ranges is a reading")
    zeros = classify_scan(np.zeros(10), 0.0, 0.1, 0.12, 3.5, zero_no_return=True)
    assert blind_scan(zeros, 10).startswith("all 10 ranges are no return")
    assert verdict([np.inf] * 9 + [1.0]) is None and verdict([np.inf] * 5 + [0.0] * 5) is None


def test_lds_zeros_are_no_return_in_runs_and_dropouts_alone():
    from minitask5.scan import classify_scan, zero_means_no_return

    # the LDS-01 sends 0.0 where a Gazebo laser sends +inf: five open beams, then a wall with a lone dropout
    ranges = np.array([0.0] * 5 + [1.0, 1.0, 0.0, 1.0, 1.0])
    gazebo = np.where(ranges == 0.0, np.inf, ranges)
    assert zero_means_no_return(ranges, "auto") and not zero_means_no_return(gazebo, "auto")
    assert zero_means_no_return(gazebo, "true") and not zero_means_no_return(ranges, "false")
    lds = classify_scan(ranges, 0.0, 0.1, 0.12, 3.5, zero_no_return=True)
    inf = classify_scan(gazebo, 0.0, 0.1, 0.12, 3.5)
    assert np.allclose(lds.no_return_angles, inf.no_return_angles)
    assert np.allclose(lds.no_return_angles, 0.1 * np.arange(5))
    assert np.allclose(lds.hits, inf.hits) and lds.hit_ranges.size == 4  # the lone 0.0 is neither
    ignored = classify_scan(ranges, 0.0, 0.1, 0.12, 3.5, zero_no_return=False)
    assert ignored.no_return_angles.size == 0 and ignored.hit_ranges.size == 4
    with pytest.raises(ValueError, match="no_return_zero must be one of auto, true, false"):
        zero_means_no_return(ranges, "sometimes")


def test_an_lds_scan_with_zeros_maps_the_open_corridor_as_a_gazebo_scan_does():
    from minitask5.mapping.occupancy import OccupancyGrid
    from minitask5.scan import classify_scan, zero_means_no_return

    # a corridor 1 m wide and open ahead beyond the laser's range: the far beams are no return
    angles = np.radians(np.arange(360))
    with np.errstate(divide="ignore"):
        side = np.abs(0.5 / np.sin(angles))
    ranges = np.where(side <= 3.5, side, 0.0)
    grids = []
    for mode in ("auto", "false"):
        grid = OccupancyGrid()
        grid.update((0.0, 0.0, 0.0), classify_scan(ranges, 0.0, math.radians(1), 0.12, 3.5,
                                                   zero_no_return=zero_means_no_return(ranges, mode)))
        grids.append(grid)
    free_ahead = [int(g.observed[g.geometry.cell_of(3.0, 0.0)]) for g in grids]
    assert free_ahead == [1, 0]  # read as the LDS-01 means it, the corridor ahead is open


def test_scan_matching_takes_out_an_odometry_error():
    from minitask5.mapping.occupancy import GridConfig, OccupancyGrid
    from minitask5.mapping.scan_match import MatchConfig, matched_poses
    from minitask5.scan import classify_scan
    from minitask5.sim.laser import Laser, LaserConfig
    from minitask5.sim.scene import build_scene
    from minitask5.world import open_world

    world = open_world("comp4034_training")
    laser = Laser(build_scene(world), LaserConfig(noise_std=0.01))
    cfg = laser.config
    true_poses = [(-1.5, 4.2 - 0.05 * i, -math.pi / 2) for i in range(40)]
    drift = [(0.0, 0.0, 0.0) if i < 10 else (0.004 * (i - 9), 0.0, 0.002 * (i - 9)) for i in range(40)]
    odometry = [(x + d[0], y + d[1], yaw + d[2]) for (x, y, yaw), d in zip(true_poses, drift)]
    rng = np.random.default_rng(0)
    scans = [classify_scan(laser.scan(*pose, rng), cfg.angle_min, cfg.angle_increment, cfg.range_min, cfg.range_max)
             for pose in true_poses]
    grid = OccupancyGrid(GridConfig(initial_extent=(-5, -5, 7, 7), fixed_extent=True))
    poses = matched_poses(grid, odometry, scans, MatchConfig())
    odometry_error = math.hypot(odometry[-1][0] - true_poses[-1][0], odometry[-1][1] - true_poses[-1][1])
    matched_error = math.hypot(poses[-1][0] - true_poses[-1][0], poses[-1][1] - true_poses[-1][1])
    assert odometry_error > 0.1 and matched_error < 0.05, (odometry_error, matched_error)  # 0.12 -> 0.04 m
    assert abs(poses[-1][2] - true_poses[-1][2]) < 0.02


def test_a_lone_inf_between_hits_is_a_dropout_not_open_space():
    from minitask5.scan import classify_scan, runs_at_least

    assert runs_at_least(np.array([1, 0, 1, 1, 0, 1, 1, 1, 0], bool), 3).tolist() == \
        [False, False, False, False, False, True, True, True, False]
    ranges = np.array([1.0, np.inf, 1.0, 1.0, np.inf, np.inf, 1.0] + [np.inf] * 4)
    points = classify_scan(ranges, 0.0, 0.1, 0.12, 3.5)
    assert points.hits.shape[0] == 4 and np.allclose(points.no_return_angles, [0.7, 0.8, 0.9, 1.0])

    from minitask5.mapping.occupancy import GridConfig, OccupancyGrid

    # a wall 1 m ahead seen by 60 beams, two of them corrupted to +inf: nothing beyond the wall is cleared
    beams = np.full(60, 1.0)
    beams[[20, 41]] = np.inf
    grid = OccupancyGrid(GridConfig(initial_extent=(-1, -2, 4, 2)))
    grid.update((0.0, 0.0, 0.0), classify_scan(beams / np.cos(np.linspace(-0.3, 0.3, 60)), -0.3, 0.6 / 59, 0.12, 3.5))
    beyond = grid.geometry.cell_of(2.0, 0.0)
    assert not grid.observed[beyond]


def test_a_scan_thinned_to_16_beams_keeps_every_22_5_degrees_as_the_original_design_read():
    ranges = np.arange(360, dtype=float) / 100 + 0.5  # beam i reads 0.5 + i / 100 m
    full = classify_scan(ranges, -math.pi, math.radians(1), 0.12, 3.5)
    thin = classify_scan(ranges, -math.pi, math.radians(1), 0.12, 3.5, beams=16)
    assert full.hit_ranges.size == 301 and thin.hit_ranges.size == 14  # beams beyond 3.5 m are dropped in both
    assert np.allclose(np.diff(thin.hit_angles), math.radians(22.5), atol=math.radians(0.5))
    assert thin.hit_ranges[1] == pytest.approx(0.5 + 22 / 100)  # beam 22 (22.5 degrees rounded down)
    assert classify_scan(ranges, 0.0, 0.01, 0.12, 3.5, beams=400).hit_ranges.size == 301  # more than there are: all
    gap = np.full(360, 1.0)
    gap[264:276] = np.inf  # a doorway 12 beams wide: beam 270 is no return, not a dropout
    assert classify_scan(gap, 0.0, math.radians(1), 0.12, 3.5, beams=16).no_return_angles.size == 1


def test_nearest_scoring_marks_cells_unreachable_not_whole_frontiers_as_the_original_design_did():
    geometry = GridGeometry(0.5, 0.0, 0.0, 20, 10)
    free = np.zeros((10, 20), bool)
    unknown = np.zeros((10, 20), bool)
    free[:, :10], unknown[:, 10:] = True, True  # one frontier along x = 4.75, rows 0..9
    robot = (1.0, 0.25)
    config = FrontierConfig(scoring="nearest")
    first = find_frontiers(free, unknown, geometry, robot, config)[0]
    assert first.goal == pytest.approx((4.75, 0.25)) and first.score == pytest.approx(3.75)
    second = find_frontiers(free, unknown, geometry, robot, config, blacklist=Blacklist((first.goal,), 0.4))[0]
    assert second.goal == pytest.approx((4.75, 0.75))  # the next cell of the same frontier
    everything = [geometry.center_of(r, 9) for r in range(10)]
    assert find_frontiers(free, unknown, geometry, robot, config, blacklist=Blacklist(tuple(everything), 0.4)) == []


def test_the_global_frame_comes_from_tf_when_someone_publishes_it_and_from_own_matching_otherwise():
    from minitask5.explorer.localisation import ODOMETRY, OWN, TF, localisation_source

    assert localisation_source("auto", True, True, 0.0, 3.0) == TF  # amcl, SLAM or the simulator
    assert localisation_source("auto", False, True, 1.0, 3.0) is None  # a localiser may still be starting
    assert localisation_source("auto", False, True, 3.0, 3.0) == OWN
    assert localisation_source("auto", False, False, 10.0, 3.0) is None  # not even odometry yet
    assert localisation_source("always", True, True, 0.0, 3.0) == OWN
    assert localisation_source("never", True, True, 0.0, 3.0) == TF
    assert localisation_source("never", False, True, 4.0, 3.0) is None
    assert localisation_source("never", False, True, 5.0, 3.0) == ODOMETRY
    with pytest.raises(ValueError, match="localise must be one of auto, always, never"):
        localisation_source("sometimes", True, True, 0.0, 3.0)


def test_own_localisation_keeps_a_real_tb3_on_the_world_while_odometry_drifts_away():
    """A drive round the training world with the real-TurtleBot3 laser (LDS zeros, dropouts, range noise)
    and odometry that counts 2 % more distance and 3 % more turn: matched poses stay within a few cm."""
    from minitask5.bench.localise_bench import drive, run_matcher

    spawn, recorded = drive(seed=4)
    _, errors = run_matcher(spawn, recorded)
    odometry_worst = max(r.odom_error for r in recorded)
    assert odometry_worst > 0.2 and max(errors) < 0.15 and np.mean(errors) < 0.06, (odometry_worst, max(errors))


def test_a_beam_with_no_return_does_not_clear_a_wall_the_grid_holds():
    """A dark wall loses returns (the LDS-01 reads them as no return): those beams must not wipe it."""
    wall = np.full(60, 1.0) / np.cos(np.linspace(-0.3, 0.3, 60))  # a wall 1 m ahead
    grid = OccupancyGrid()
    for _ in range(3):
        grid.update((0.0, 0.0, 0.0), classify_scan(wall, -0.3, 0.6 / 59, 0.12, 3.5))
    cell = grid.geometry.cell_of(1.02, 0.0)
    assert grid.occupied()[cell]
    lost = classify_scan(np.zeros(60), -0.3, 0.6 / 59, 0.12, 3.5, zero_no_return=True)  # every return lost
    for _ in range(20):
        grid.update((0.0, 0.0, 0.0), lost)
    assert grid.occupied()[cell] and not grid.observed[grid.geometry.cell_of(2.0, 0.0)]
    assert grid.free()[grid.geometry.cell_of(0.5, 0.0)]  # in front of the wall it still clears
    open_grid = OccupancyGrid(GridConfig(no_return_stops_at_walls=False))  # the old reading wipes the wall
    for _ in range(3):
        open_grid.update((0.0, 0.0, 0.0), classify_scan(wall, -0.3, 0.6 / 59, 0.12, 3.5))
    for _ in range(20):
        open_grid.update((0.0, 0.0, 0.0), lost)
    assert not open_grid.occupied()[cell]


def test_sectors_name_the_nearest_hit_ahead_and_behind_and_the_mean_clearance_beside():
    from minitask5.scan import FRONT_HALF_ANGLE, sectors

    angles = np.array([0.0, FRONT_HALF_ANGLE + 0.01, 1.0, 2 * np.pi - 0.3, np.pi, -1.0])
    ranges = np.array([2.0, 0.4, 1.0, 1.5, 0.7, 3.0])
    around = sectors(angles, ranges, limit=3.5)
    assert around.front == 1.5  # 2 pi - 0.3 is -0.3: ahead; the beam just outside the sector is not
    assert around.back == 0.7
    assert around.left == np.mean([0.4, 1.0]) and around.right == np.mean([1.5, 3.0])
    empty = sectors(np.zeros(0), np.zeros(0), limit=3.5)
    assert (empty.front, empty.back, empty.left, empty.right) == (3.5, 3.5, 3.5, 3.5)


def test_one_blacklist_says_what_the_same_goal_is_for_points_cells_and_grids():
    geometry = GridGeometry(0.05, -2.0, -2.0, 80, 80)
    blacklist = Blacklist(((0.0, 0.0), (1.0, -0.5)), tolerance=0.4)
    assert (0.3, 0.2) in blacklist and (0.0, 0.41) not in blacklist and (1.0, -0.1) in blacklist
    assert (0.5, 0.5) not in Blacklist() and len(blacklist.plus((1.5, 1.5))) == 3
    rows, cols = np.nonzero(np.ones(geometry.shape, dtype=bool))
    centres = geometry.centers_of(rows, cols)
    inside = ~blacklist.clear_of(centres)
    assert np.array_equal(inside, np.array([tuple(c) in blacklist for c in centres]))
    covered = blacklist.mask(geometry, margin_cells=1)[rows, cols]
    assert np.all(covered[inside])  # with a cell of margin the grid covers every cell a goal check would refuse
    assert not Blacklist().mask(geometry).any()
