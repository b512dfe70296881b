"""Simulator core: ray casting, laser, camera projection, collisions, tiles, determinism."""
import math

import numpy as np
import pytest

from minitask5.robot import WAFFLE
from minitask5.sim.camera import Camera, CameraConfig
from minitask5.sim.collision import OrientedBoxes, rectangle_overlaps_boxes
from minitask5.sim.laser import Laser, LaserConfig
from minitask5.sim.raycast import first_hits, ray_circle_distances, ray_segment_distances, unit_vectors
from minitask5.sim.scene import build_scene
from minitask5.sim.simulator import SimConfig, Simulator
from minitask5.world import open_world, parse_world

RED = [0.8, 0.05, 0.05]


def world(**parts):
    data = {"name": "t", "robot": {"pose": [0.0, 0.0, 0.0]}}
    data.update(parts)
    return parse_world(data)


def box_wall(x, y, length, yaw=0.0, thickness=0.1, height=2.5):
    return {"center": [x, y], "size": [length, thickness], "yaw": yaw, "height": height}


# ----------------------------------------------------------------------------- ray casting

def test_ray_hits_segment_at_hand_computed_distance():
    segments = np.array([[[2.0, -1.0], [2.0, 1.0]]])
    d = ray_segment_distances(np.zeros(2), unit_vectors(np.array([0.0, math.atan2(0.5, 2.0), math.pi])), segments)
    assert d[0, 0] == pytest.approx(2.0)
    assert d[1, 0] == pytest.approx(math.hypot(2.0, 0.5))
    assert math.isinf(d[2, 0])


def test_ray_hits_circle_front_rim_and_respects_t_min():
    circles = np.array([[3.0, 0.0, 0.5]])
    d = ray_circle_distances(np.zeros(2), unit_vectors(np.array([0.0, math.pi / 2])), circles)
    assert d[0, 0] == pytest.approx(2.5) and math.isinf(d[1, 0])
    inside = ray_circle_distances(np.array([3.0, 0.0]), unit_vectors(np.array([0.0])), circles)
    assert inside[0, 0] == pytest.approx(0.5)  # from inside, the far rim
    skipped = ray_circle_distances(np.zeros(2), unit_vectors(np.array([0.0])), circles, t_min=2.6)
    assert skipped[0, 0] == pytest.approx(3.5)


def test_first_hit_picks_the_nearest_shape():
    segments = np.array([[[4.0, -1.0], [4.0, 1.0]]])
    circles = np.array([[2.0, 0.0, 0.2]])
    d, which = first_hits(np.zeros(2), unit_vectors(np.array([0.0])), segments, circles)
    assert d[0] == pytest.approx(1.8) and which[0] == 1


def test_laser_ranges_against_walls_cylinders_and_rotated_boxes():
    w = world(walls=[box_wall(2.05, 0.0, 4.0, yaw=math.pi / 2)],  # face at x = 2.0
              obstacles=[{"id": "c", "shape": "cylinder", "center": [0.0, 1.5], "radius": 0.25, "height": 1.0},
                         {"id": "d", "shape": "box", "center": [-2.0, 0.0], "size": [1.0, 1.0],
                          "yaw": math.pi / 4, "height": 1.0},
                         {"id": "low", "shape": "box", "center": [0.0, -1.0], "size": [0.2, 0.2], "height": 0.05}])
    laser = Laser(build_scene(w), LaserConfig(noise_std=0.0))
    r = laser.true_ranges(0.0, 0.0, 0.0)
    assert r[0] == pytest.approx(2.0, abs=1e-9)  # wall straight ahead
    assert r[90] == pytest.approx(1.25, abs=1e-9)  # cylinder to the left: 1.5 - 0.25
    assert r[180] == pytest.approx(2.0 - math.sqrt(0.5), abs=1e-9)  # diamond's corner behind
    assert math.isinf(r[270])  # the low block is under the scan plane; nothing else within 3.5 m
    assert r[45] == pytest.approx(2.0 * math.sqrt(2.0), abs=1e-9)


def test_laser_no_return_and_noise_options():
    w = world(walls=[box_wall(1.05, 0.0, 4.0, yaw=math.pi / 2)])
    scene = build_scene(w)
    zero = Laser(scene, LaserConfig(noise_std=0.0, no_return_zero=True)).scan(0, 0, 0, np.random.default_rng(0))
    assert zero[180] == 0.0 and zero[0] == pytest.approx(1.0)
    noisy = Laser(scene, LaserConfig(noise_std=0.01)).scan(0, 0, 0, np.random.default_rng(0))
    assert noisy[0] != pytest.approx(1.0, abs=1e-6) and noisy[0] == pytest.approx(1.0, abs=0.05)
    assert noisy.dtype == np.float32 and np.isinf(noisy[180])


def test_an_lds_loses_returns_on_dark_far_surfaces_and_at_grazing_angles():
    def lost_share(wall_color, distance, beams, **cfg):
        w = world(walls=[{**box_wall(distance + 0.05, 0.0, 20.0, yaw=math.pi / 2), "color": wall_color}])
        laser = Laser(build_scene(w), LaserConfig(noise_std=0.0, no_return_zero=True, **cfg))
        rng = np.random.default_rng(1)
        scans = np.array([laser.scan(0, 0, 0, rng)[beams] for _ in range(200)])
        return float(np.mean(scans == 0.0))

    ahead, oblique = np.arange(-5, 6) % 360, np.r_[75:80]  # 0-5 deg and 75-80 deg off the wall's normal
    lds = dict(dropout=0.01, dark_dropout=0.5, grazing_dropout=0.5)
    assert lost_share([0.8, 0.8, 0.8], 1.0, ahead) == 0.0  # Gazebo: every return
    white_near, black_near = lost_share([0.8, 0.8, 0.8], 1.0, ahead, **lds), lost_share([0.05] * 3, 1.0, ahead, **lds)
    black_far = lost_share([0.05] * 3, 3.0, ahead, **lds)
    assert white_near < 0.03 and black_near < 0.1 < 0.3 < black_far < 0.5  # dark and far: about 0.5 x 0.95 x 0.73
    grazing = lost_share([0.8, 0.8, 0.8], 0.5, oblique, **lds)  # 75-80 deg: about half of 0.5 beyond 60 deg
    assert 0.15 < grazing < 0.45


def test_the_lds_noise_grows_with_range():
    w = world(walls=[box_wall(3.05, 0.0, 20.0, yaw=math.pi / 2), box_wall(-0.45, 0.0, 20.0, yaw=math.pi / 2)])
    laser = Laser(build_scene(w), LaserConfig(noise_std=0.01, noise_relative=0.0175))
    rng = np.random.default_rng(2)
    scans = np.array([laser.scan(0, 0, 0, rng) for _ in range(300)])
    assert np.std(scans[:, 0]) == pytest.approx(3.0 * 0.0175, rel=0.15)  # 3 m ahead: 5 cm
    assert np.std(scans[:, 180]) == pytest.approx(0.01, rel=0.15)  # 0.4 m behind: the 1 cm floor


# ----------------------------------------------------------------------------- camera

def render(w, x=0.0, y=0.0, yaw=0.0, **cfg):
    camera = Camera(build_scene(w), CameraConfig(**cfg))
    return camera, camera.render(x, y, WAFFLE.camera_height, yaw, np.random.default_rng(0))


def is_red(px):
    return px[..., 0] > 120 and px[..., 1] < 60 and px[..., 2] < 60


def test_red_cylinder_ahead_lands_in_centre_columns_at_expected_height():
    hydrant = {"id": "h", "kind": "red", "shape": "cylinder", "center": [2.15, 0.0], "radius": 0.15, "height": 0.7}
    camera, image = render(world(objects=[hydrant]))
    red = (image[..., 0] > 120) & (image[..., 1] < 60) & (image[..., 2] < 60)
    rows, cols = np.nonzero(red)
    f, cy = camera.config.fx, camera.config.cy
    assert cols.mean() == pytest.approx(320, abs=1.5)
    # front rim at depth 2.0 m: half-width atan(0.15/2.15) in pixels, top/bottom from pinhole projection
    assert cols.max() - cols.min() + 1 == pytest.approx(2 * f * 0.15 / math.sqrt(2.15 ** 2 - 0.15 ** 2), abs=3)
    z = WAFFLE.camera_height
    assert rows.min() == pytest.approx(cy - f * (0.7 - z) / 2.0, abs=2)
    assert rows.max() == pytest.approx(cy + f * z / 2.0, abs=2)


def test_tile_ahead_appears_below_the_horizon_foreshortened():
    camera, image = render(world(tiles=[{"center": [1.25, 0.0], "size": [0.5, 0.5]}]))
    blue = (image[..., 2] > 200) & (image[..., 0] < 40) & (image[..., 1] < 40)
    rows, cols = np.nonzero(blue)
    f, cy, z = camera.config.fx, camera.config.cy, WAFFLE.camera_height
    assert rows.min() > cy
    assert rows.min() == pytest.approx(cy + f * z / 1.5, abs=2)  # far edge at 1.5 m
    assert rows.max() == pytest.approx(cy + f * z / 1.0, abs=2)  # near edge at 1.0 m
    near_width = np.count_nonzero(blue[rows.max() - 1])
    far_width = np.count_nonzero(blue[rows.min() + 1])
    assert near_width > 1.4 * far_width  # nearer edge is wider: perspective


def test_nearer_object_hides_a_farther_one():
    near = {"id": "g", "kind": "green", "shape": "box", "center": [1.5, 0.0], "size": [0.5, 0.5], "height": 1.0}
    far = {"id": "h", "kind": "red", "shape": "cylinder", "center": [3.0, 0.0], "radius": 0.15, "height": 0.7}
    _, image = render(world(objects=[near, far]))
    centre = image[:, 300:340]
    assert not ((centre[..., 0] > 120) & (centre[..., 1] < 60)).any()  # red hidden behind green
    _, alone = render(world(objects=[far]))
    assert ((alone[:, 300:340, 0] > 120) & (alone[:, 300:340, 1] < 60)).any()


def test_short_object_does_not_hide_the_wall_above_it():
    wall = box_wall(3.05, 0.0, 6.0, yaw=math.pi / 2)
    can = {"id": "can", "shape": "cylinder", "center": [1.0, 0.0], "radius": 0.05, "height": 0.23,
           "color": [0.9, 0.9, 0.0]}
    camera, image = render(world(walls=[wall], obstacles=[can]))
    column = image[:, 320]
    wall_rows = np.nonzero(np.all(np.abs(column.astype(int) - column[150].astype(int)) < 3, axis=1))[0]
    assert wall_rows.min() < 150 < camera.config.cy  # wall visible above the can
    assert column[int(camera.config.cy) + 5][2] < 60  # can (yellow) just below the horizon


def test_camera_noise_and_lighting_are_seeded():
    w = world(walls=[box_wall(2.05, 0.0, 4.0, yaw=math.pi / 2)])
    cam = Camera(build_scene(w), CameraConfig(width=64, height=48, noise_std=5.0, lighting_variation=0.2))
    a = cam.render(0, 0, 0.117, 0.0, np.random.default_rng(3))
    b = cam.render(0, 0, 0.117, 0.0, np.random.default_rng(3))
    c = cam.render(0, 0, 0.117, 0.0, np.random.default_rng(4))
    assert np.array_equal(a, b) and not np.array_equal(a, c)


# ----------------------------------------------------------------------------- collisions and tiles

def test_oriented_box_overlap_matches_separating_axes():
    boxes = OrientedBoxes.from_corners(np.array([
        [[0.5, -0.5], [1.5, -0.5], [1.5, 0.5], [0.5, 0.5]],  # touching the right edge
        [[0.0, 0.55], [0.5, 1.05], [0.0, 1.55], [-0.5, 1.05]],  # a diamond 0.05 m above the top edge
    ]))
    half = np.array([0.5, 0.5])
    assert rectangle_overlaps_boxes(np.zeros(2), half, 0.0, boxes).tolist() == [True, False]
    assert rectangle_overlaps_boxes(np.array([-0.01, 0.0]), half, 0.0, boxes).tolist() == [False, False]
    assert rectangle_overlaps_boxes(np.zeros(2), half, math.pi / 4, boxes).tolist() == [True, True]


def drive(sim, v, w, seconds):
    for _ in range(int(round(seconds / sim.config.physics_dt))):
        sim.command(v, w)
        sim.step()


def test_driving_into_a_wall_stops_at_contact_and_counts_once():
    sim = Simulator(world(walls=[box_wall(1.05, 0.0, 4.0, yaw=math.pi / 2)]))
    drive(sim, 0.26, 0.0, 8.0)
    front = sim.body.x + WAFFLE.footprint_center_x + WAFFLE.length / 2
    assert front == pytest.approx(1.0, abs=1e-3) and front <= 1.0
    assert len(sim.collisions) == 1 and sim.collisions[0].what == "wall 0"
    assert sim.body.v == 0.0
    drive(sim, -0.2, 0.0, 1.0)  # back off, then hit it again: a second contact
    drive(sim, 0.2, 0.0, 3.0)
    assert len(sim.collisions) == 2
    assert sim.path_length == pytest.approx((1.0 - (WAFFLE.footprint_center_x + WAFFLE.length / 2)) + 0.4, abs=0.05)


def test_turning_in_place_next_to_a_wall_is_blocked_without_passing_through():
    sim = Simulator(world(walls=[box_wall(0.0, 0.208, 4.0)]))  # wall face 0.005 m from the body's side
    drive(sim, 0.0, 1.0, 2.0)
    corners = WAFFLE.footprint(sim.body.x, sim.body.y, sim.body.yaw).as_array()
    assert corners[:, 1].max() <= 0.158 + 1e-6
    assert abs(sim.body.yaw) < 0.2  # the corner swings into the wall almost at once
    assert len(sim.collisions) == 1


def test_tile_entries_count_each_time_the_footprint_starts_to_overlap():
    sim = Simulator(world(tiles=[{"center": [1.0, 0.0], "size": [0.5, 0.5]}]))
    drive(sim, 0.26, 0.0, 7.0)  # over the tile and beyond
    assert len(sim.tile_entries) == 1 and sim.tile_entries[0].what == "tile 0"
    entry_x = sim.tile_entries[0].x + WAFFLE.footprint_center_x + WAFFLE.length / 2
    assert entry_x == pytest.approx(0.75, abs=0.01)
    assert not sim.contacts.tiles_touched(sim.body.x, sim.body.y, sim.body.yaw).any()
    drive(sim, -0.26, 0.0, 3.0)  # back over it: a second entry
    assert len(sim.tile_entries) == 2
    assert not sim.collisions


def test_velocity_and_acceleration_limits_and_command_timeout():
    sim = Simulator(world())
    sim.command(1.0, 5.0)
    sim.step()
    assert sim.body.v == pytest.approx(0.01) and sim.body.w == pytest.approx(0.04)  # 1 m/s^2, 4 rad/s^2
    drive(sim, 1.0, 5.0, 1.0)
    assert sim.body.v == pytest.approx(WAFFLE.max_linear_speed)
    assert sim.body.w == pytest.approx(WAFFLE.max_angular_speed)
    for _ in range(150):  # no command for 1.5 s: stop after the 0.5 s timeout
        sim.step()
    assert sim.body.v == 0.0 and sim.body.w == 0.0


def test_spawn_inside_a_wall_is_refused_with_the_pose_field_named():
    with pytest.raises(ValueError, match="robot: field 'pose': .* overlaps wall 0"):
        Simulator(world(walls=[box_wall(0.0, 0.0, 2.0)]))


def test_odometry_drifts_and_map_to_odom_restores_the_true_pose():
    sim = Simulator(open_world("comp4034_training"), SimConfig(seed=1))
    drive(sim, 0.0, 1.0, 2.0)
    drive(sim, 0.2, 0.3, 6.0)
    mx, my, myaw = sim.map_to_odom()
    c, s = math.cos(myaw), math.sin(myaw)
    x = mx + c * sim.odom.x - s * sim.odom.y
    y = my + s * sim.odom.x + c * sim.odom.y
    assert (x, y) == pytest.approx((sim.body.x, sim.body.y), abs=1e-9)
    spawn = sim.world.robot_pose
    odom_in_map = (spawn.x + sim.odom.x * math.cos(spawn.yaw), spawn.y + sim.odom.x * math.sin(spawn.yaw))
    assert odom_in_map != pytest.approx((sim.body.x, sim.body.y), abs=1e-4)  # it does drift
    assert 0.0 < sim.odom_error() <= sim.max_odom_error
    assert sim.stats()["max_odom_error_m"] == pytest.approx(sim.max_odom_error, abs=1e-3)


def test_odometry_scale_errors_drift_with_distance_and_turn():
    from minitask5.sim.simulator import OdometryNoise

    biased = OdometryNoise(linear=0.0, angular=0.0, yaw_drift=0.0, linear_scale_error=0.02, angular_scale_error=0.03)
    sim = Simulator(world(), SimConfig(odometry_noise=biased))
    drive(sim, 0.2, 0.0, 10.0)  # about 2 m straight on
    assert sim.odom.x == pytest.approx(1.02 * sim.body.x, rel=1e-6)
    body_start, odom_start = sim.body.yaw, sim.odom.yaw
    drive(sim, 0.0, 1.0, 1.5)  # a quarter turn on the spot, give or take: odometry counts 3 % more
    assert sim.odom.yaw - odom_start == pytest.approx(1.03 * (sim.body.yaw - body_start), rel=1e-6)


def test_a_curvature_error_turns_odometry_in_proportion_to_the_distance_driven_straight():
    from minitask5.sim.simulator import OdometryNoise

    uneven = OdometryNoise(linear=0.0, angular=0.0, yaw_drift=0.0, curvature_error=0.05)
    sim = Simulator(world(), SimConfig(odometry_noise=uneven))
    drive(sim, 0.2, 0.0, 10.0)  # about 2 m straight on: odometry believes it turned 0.1 rad to the left
    assert sim.body.yaw == pytest.approx(sim.world.robot_pose.yaw, abs=1e-9)
    assert sim.odom.yaw == pytest.approx(0.05 * sim.path_length, rel=1e-3)
    assert sim.odom.y > 0.05  # and so places itself off to that side


def test_the_lagged_localiser_corrects_every_period_and_holds_in_between():
    from minitask5.sim.localiser import LocaliserModel

    spawn = (1.0, 2.0, 0.5)
    truth = [(1.0 + 0.01 * t, 2.0, 0.5) for t in range(10)]  # the correction odometry drift calls for
    lagged = LocaliserModel("lagged", spawn, period=2.0)
    published = [lagged.map_to_odom(float(t), truth[t]) for t in range(10)]
    assert published == [truth[0]] * 2 + [truth[2]] * 2 + [truth[4]] * 2 + [truth[6]] * 2 + [truth[8]] * 2
    assert lagged.corrections == 5
    assert LocaliserModel("perfect", spawn).map_to_odom(3.0, truth[3]) == truth[3]
    assert LocaliserModel("odometry", spawn).map_to_odom(3.0, truth[3]) == spawn
    with pytest.raises(ValueError, match="one of perfect, lagged, odometry"):
        LocaliserModel("amcl", spawn)


def test_same_seed_same_run_other_seed_other_noise():
    def run(seed):
        sim = Simulator(open_world("comp4034_training"), SimConfig(seed=seed))
        drive(sim, 0.2, 0.4, 3.0)
        return sim.scan(), (sim.odom.x, sim.odom.y, sim.odom.yaw), sim.stats()

    a, b, c = run(7), run(7), run(8)
    assert np.array_equal(a[0], b[0]) and a[1] == b[1] and a[2] == b[2]
    assert not np.array_equal(a[0], c[0])


# ----------------------------------------------------------------------------- fault injection

def test_scan_faults_drop_blackout_and_corrupt_beams_from_the_seed():
    from minitask5.sim.faults import FaultConfig, Faults

    ranges = np.full(360, 2.0, dtype=np.float32)
    faults = Faults(FaultConfig(scan_drop=0.2, scan_bad_beams=0.05), np.random.default_rng(3))
    published = [faults.scan(ranges, 0.2 * i) for i in range(500)]
    lost = sum(p is None for p in published)
    assert 70 < lost < 130  # about a fifth
    bad = np.concatenate([~np.isfinite(p) for p in published if p is not None])
    assert 0.04 < bad.mean() < 0.06 and np.isnan(np.concatenate([p for p in published if p is not None])).any()
    assert np.all(ranges == 2.0)  # the input is not changed
    again = Faults(FaultConfig(scan_drop=0.2, scan_bad_beams=0.05), np.random.default_rng(3))
    assert [p is None for p in published] == [again.scan(ranges, 0.2 * i) is None for i in range(500)]
    blackout = Faults(FaultConfig(scan_blackout_every=10.0, scan_blackout_duration=2.0), np.random.default_rng(1))
    lost_times = [0.2 * i for i in range(1500) if blackout.scan(ranges, 0.2 * i) is None]
    assert blackout.blackout.count >= 10 and len(lost_times) >= 10 * 9  # spells of 2 s at 5 Hz


def test_camera_faults_freeze_darken_and_drop_frames():
    from minitask5.sim.faults import FaultConfig, Faults

    frames = [np.full((4, 4, 3), i, dtype=np.uint8) for i in range(1, 201)]
    frozen = Faults(FaultConfig(camera_freeze_every=5.0, camera_freeze_duration=1.0), np.random.default_rng(0))
    out = [frozen.image(f, 0.1 * i) for i, f in enumerate(frames)]
    repeats = sum(out[i] is out[i - 1] for i in range(1, len(out)))
    assert frozen.freeze.count >= 2 and repeats >= 8 * frozen.freeze.count - 2
    dark = Faults(FaultConfig(camera_dark_every=5.0, camera_dark_factor=0.1), np.random.default_rng(0))
    bright = np.full((4, 4, 3), 200, dtype=np.uint8)
    levels = {int(dark.image(bright, 0.1 * i)[0, 0, 0]) for i in range(200)}
    assert levels == {200, 20}
    dropped = Faults(FaultConfig(camera_drop=0.5), np.random.default_rng(0))
    assert 70 < sum(dropped.image(bright, 0.1 * i) is None for i in range(200)) < 130


def test_wheel_slip_moves_the_body_less_than_odometry_says():
    from minitask5.sim.faults import FaultConfig

    def run(faults):
        sim = Simulator(world(), SimConfig(seed=2, faults=faults))
        drive(sim, 0.2, 0.0, 10.0)
        return sim

    steady, slipping = run(FaultConfig()), run(FaultConfig(slip_every=2.0, slip_duration=1.0, slip_factor=0.2))
    assert slipping.faults.slip.count >= 2
    assert slipping.body.x < steady.body.x - 0.2  # the body lagged during the slips
    assert slipping.odom.x == pytest.approx(steady.odom.x, abs=0.05)  # the wheels turned in full
    assert slipping.stats()["faults"]["wheel_slips"] == slipping.faults.slip.count


def test_the_laser_coverage_marks_the_floor_the_beams_crossed_and_not_what_lies_behind_walls_or_lost_returns():
    from minitask5.sim.coverage import coverage_from_dict

    world = open_world("comp4034_training")
    sim = Simulator(world, SimConfig(seed=1))
    x, y, yaw = sim.sensor_pose(WAFFLE.scan_xyz)
    sim.published_scan()
    seen, geometry = sim.coverage.seen.copy(), sim.coverage.geometry
    assert seen[geometry.cell_of(x, y - 1.5)]  # down the spawn corridor
    assert not seen[geometry.cell_of(x + 1.5, y)]  # beyond the corridor's east wall
    assert not seen[geometry.cell_of(1.0, -1.0)]  # the far room
    back = coverage_from_dict(sim.stats(with_coverage=True)["laser_seen"])
    assert back[0] == geometry and np.array_equal(back[1], seen)

    sim.coverage.seen[:] = False
    sim.coverage._marked_at = None
    lost = np.zeros(sim.config.laser.beams, dtype=np.float32)  # every return lost (zeros)
    sim._mark_coverage(lost)
    beside_the_wall = geometry.cell_of(x - 0.4, y)  # only beams that hit the corridor's west wall cross it
    assert seen[beside_the_wall] and not sim.coverage.seen[beside_the_wall]
    assert sim.coverage.seen[geometry.cell_of(x, y - 1.5)]  # down the corridor nothing lies within range_max
    sim.coverage.seen[:] = False
    sim._mark_coverage(sim.scan())  # at the same pose: not marked again (a still robot adds nothing)
    assert not sim.coverage.seen.any()


def test_the_clearance_shortcut_gives_the_exact_tests_answers_along_random_walks():
    """BodyContacts skips the exact overlap tests while the footprint's centre has moved less than its last
    measured gap; along random walks through the training arena (walls, boxes, hydrants, tiles) every answer is
    the exact tests' own."""
    from minitask5.sim.collision import rectangle_overlaps_circles
    from minitask5.sim.contacts import BodyContacts, _footprint_center

    scene = build_scene(open_world("comp4034_training"))
    contacts = BodyContacts(scene)
    solids = OrientedBoxes.from_corners(scene.box_corners)
    tiles = OrientedBoxes.from_corners(scene.tile_corners)
    half = np.array([WAFFLE.length / 2.0, WAFFLE.width / 2.0])
    rng = np.random.default_rng(7)
    low, high = scene.box_corners.reshape(-1, 2).min(axis=0), scene.box_corners.reshape(-1, 2).max(axis=0)
    touched = 0
    for _ in range(12):
        x, y, yaw = rng.uniform(low[0], high[0]), rng.uniform(low[1], high[1]), rng.uniform(-math.pi, math.pi)
        for _ in range(150):
            x, y, yaw = x + rng.normal(0, 0.02), y + rng.normal(0, 0.02), yaw + rng.normal(0, 0.1)
            margin = float(rng.choice([0.0, 0.002, 0.05]))
            center = _footprint_center(x, y, yaw)
            exact = rectangle_overlaps_boxes(center, half, yaw, solids, margin).any() or \
                rectangle_overlaps_circles(center, half, yaw, scene.circles, margin).any()
            assert (contacts.solid_touched(x, y, yaw, margin) is not None) == exact
            touched += exact
            assert np.array_equal(contacts.tiles_touched(x, y, yaw), rectangle_overlaps_boxes(center, half, yaw, tiles))
    assert 0 < touched < 1800  # walks that touch and walks that do not
