"""The navigator drives the simulated waffle through passages narrower than its footprint plus twice the safety
margin (issue 15: a straight passage of 0.45 m must be passable; the training world's green box leaves 0.41 m
to the corridor's wall, where missions stood for up to 30 s).

Closed loop without ROS: the simulator (Gazebo-like laser noise, true collisions) and the navigator core over the
world's own map, scans at 5 Hz and control at 10 Hz as the nodes run them.
"""
import math
from dataclasses import replace

import numpy as np
import pytest

from minitask5.common.gridgeom import GridGeometry
from minitask5.maps import rasterize_tiles, rasterize_world
from minitask5.navigation.costmap import Costmap
from minitask5.navigation.navigator import Navigator, NavigatorConfig, Status
from minitask5.navigation.safety import SQUEEZE_LOOKAHEAD, SafetyConfig, arc_poses, footprint_clearance, safe_command
from minitask5.navigation.sensing import NearPoints
from minitask5.robot import WAFFLE
from minitask5.scan import classify_scan
from minitask5.sim.simulator import SimConfig, Simulator
from minitask5.world import open_world, parse_world

from test_navigation_core import in_base

SCAN_PERIOD, CONTROL_PERIOD = 0.2, 0.1  # s


def wall_with_a_gap(width: float, centre_y: float):
    """A 4 m room cut in two by a 0.5 m thick wall at x = 0 with a gap ``width`` m wide centred on ``centre_y``."""
    north, south = centre_y + width / 2.0, centre_y - width / 2.0
    walls = [{"center": [0.0, (north + 2.0) / 2.0], "size": [0.5, 2.0 - north]},
             {"center": [0.0, (south - 2.0) / 2.0], "size": [0.5, 2.0 + south]},
             {"center": [0, 2.05], "size": [4.2, 0.1]}, {"center": [0, -2.05], "size": [4.2, 0.1]},
             {"center": [2.05, 0], "size": [4.2, 0.1], "yaw": math.pi / 2},
             {"center": [-2.05, 0], "size": [4.2, 0.1], "yaw": math.pi / 2}]
    return parse_world({"name": "gap", "robot": {"pose": [-1.5, 0.6, 0.0]}, "walls": walls})


def drive_through(width: float, centre_y: float, seed: int = 1, limit: float = 60.0):
    """(status, sim time s, collisions) of one goal from (-1.5, 0.6) to (1.5, -0.6) through the gap."""
    return drive(wall_with_a_gap(width, centre_y), (1.5, -0.6), seed, limit)


def drive(world, goal, seed: int = 1, limit: float = 60.0):
    """(status, sim time s, collisions) of the navigator driving from the world's spawn to ``goal`` (x, y m)
    over the world's own map and tiles."""
    sim = Simulator(world, SimConfig(seed=seed))
    grid, tiles = rasterize_world(world, 0.05, margin=0.3), rasterize_tiles(world, 0.05, margin=0.3)
    costmap = Costmap()
    costmap.set_static(grid.data, GridGeometry(0.05, grid.origin[0], grid.origin[1], grid.width, grid.height))
    costmap.set_keepout(tiles.data, GridGeometry(0.05, tiles.origin[0], tiles.origin[1], tiles.width, tiles.height))
    navigator = Navigator(costmap, NavigatorConfig())
    navigator.set_goal(goal[0], goal[1], 0.0, now=0.0)
    laser = sim.config.laser
    scan_in_base = (WAFFLE.scan_xyz[0], WAFFLE.scan_xyz[1], 0.0)
    points, clearance, status = np.zeros((0, 2)), 0.0, Status.ACTIVE
    steps_per_scan = round(SCAN_PERIOD / sim.config.physics_dt)
    steps_per_control = round(CONTROL_PERIOD / sim.config.physics_dt)
    step = 0
    while status == Status.ACTIVE and sim.time < limit:
        pose = (sim.body.x, sim.body.y, sim.body.yaw)
        if step % steps_per_scan == 0:
            scan = classify_scan(sim.scan(), laser.angle_min, laser.angle_increment, laser.range_min, laser.range_max)
            points, clearance = NearPoints()(scan, scan_in_base, costmap, pose)
        if step % steps_per_control == 0:
            out = navigator.update(sim.time, pose, points, clearance)
            sim.command(out.v, out.w)
            status = out.status
        sim.step()
        step += 1
    return status, sim.time, len(sim.collisions) + len(sim.tile_entries)


@pytest.mark.parametrize("width, centre_y", [(0.41, 0.0), (0.43, 0.027), (0.45, 0.027)])
def test_a_passage_narrower_than_the_footprint_and_both_margins_is_crawled_through(width, centre_y):
    """The footprint plus 0.03 m a side is 0.366 m wide: in these gaps (whose walls fall badly on the 0.05 m grid
    at 0.027, putting the plan 0.05 m off the middle) every goal used to end in recoveries and an abort."""
    status, seconds, collisions = drive_through(width, centre_y)
    assert (status, collisions) == (Status.SUCCEEDED, 0), (width, centre_y, seconds)
    assert seconds < 40.0


def test_a_robot_turned_in_beside_a_walls_end_slides_out_instead_of_standing_there():
    """Training world: the way into the strip between the tile at (0.32, 0.63) and the top room's south wall,
    from the corridor to its north-west. A mission stood here 40 s, its front-left corner 0.01 m under the wall's
    end, nothing in the margins' sense safe but standing still (every goal aborted, the spot closed to plans)."""
    world = open_world("comp4034_training")
    world = replace(world, robot_pose=replace(world.robot_pose, x=0.164, y=1.272, yaw=math.radians(-17.4)))
    status, seconds, touches = drive(world, (1.2, 1.15))
    assert (status, touches) == (Status.SUCCEEDED, 0), seconds
    assert seconds < 20.0


def test_the_crawl_keeps_the_squeeze_margin_and_goes_no_faster_than_squeeze_speed():
    config = SafetyConfig()
    side_walls = np.array([[x, y] for x in np.linspace(-0.3, 0.5, 33) for y in (-0.18, 0.18)])  # 0.36 m apart
    v, w, limited = safe_command(side_walls, 0.24, 0.1, config)
    # the asked arc's way round, no sharper, with the squeeze margin kept for a body length of travel
    assert limited and 0.0 < v <= config.squeeze_speed and 0.0 <= w / v <= 0.1 / 0.24
    lookahead = arc_poses(v, w, SQUEEZE_LOOKAHEAD / v, config.step, 0.0)
    assert footprint_clearance(side_walls, lookahead[1:]).min() >= config.squeeze_margin
    never = SafetyConfig(squeeze_speed=0.0)
    assert safe_command(side_walls, 0.24, 0.0, never)[:2] == (0.0, 0.0)


def test_a_body_already_inside_the_margins_slides_on_no_nearer_to_anything_and_never_into_a_wall():
    """Turned in beside a wall's end, 0.007 m off it: stopping there wedged missions for good (training world,
    (0.16, 1.27)); a slow move that takes it no nearer to anything is let through, one toward the wall is not."""
    config = SafetyConfig()
    touching = np.array([[x, y] for x in np.linspace(-0.3, 0.5, 33) for y in (-0.16, 0.18)])
    assert footprint_clearance(touching, np.zeros((1, 3)))[0] < config.squeeze_margin
    v, w, limited = safe_command(touching, 0.24, 0.0, config)
    assert limited and 0.0 < v <= config.squeeze_speed
    along = footprint_clearance(touching, arc_poses(v, w, config.horizon, config.step, config.min_horizon_distance))
    assert np.all(along >= along[0] - 0.001)
    ahead = np.concatenate([touching, [[0.09, y] for y in np.linspace(-0.1, 0.1, 9)]])  # a wall 0.01 m ahead
    v, w, _ = safe_command(ahead, 0.24, 0.0, config)
    assert v <= 0.0  # never on into it; backing straight off the way it came takes it no nearer to anything
    back = footprint_clearance(ahead, arc_poses(v, w, config.horizon, config.step, config.min_horizon_distance))
    assert np.all(back >= back[0] - 0.001)


@pytest.mark.parametrize("heading", [0.0, -0.05, -0.1])
def test_a_body_crawling_at_an_angle_beside_a_wall_is_never_wedged_there(heading):
    """hard_11 seed 3: 0.03-0.06 m off a wall on its right and angled a little toward it, asked to turn away (left),
    the crawl crept on for a second at a time until the laser's noise put the wall inside the footprint, where no
    move was left but stopping; the mission ended `stuck`. Checked over a body length, the crawl keeps the squeeze
    margin, and where every turn swings a corner in, the body backs straight off the way it came."""
    config = SafetyConfig()
    for clearance in (0.03, 0.06):
        worst, stopped, pose = drive_beside_a_wall(clearance, heading, (0.13, 0.45), config)
        assert worst >= config.squeeze_margin, (clearance, worst)
        assert stopped <= 15, (clearance, stopped)  # cycles of 150 standing still
        assert pose[1] > 0.05 or pose[0] > 0.2, (clearance, pose)  # away from the wall, or on along it: progress


def drive_beside_a_wall(clearance: float, heading: float, asked, config: SafetyConfig, cycles: int = 150):
    """(worst true clearance m, cycles stopped, final pose) of a body that starts ``clearance`` m off a straight
    wall on its right, at ``heading`` rad to it, asked for the same command each 0.1 s cycle (the laser's noise,
    0.01 m, drawn afresh each cycle)."""
    rng = np.random.default_rng(4)
    wall_y = -(WAFFLE.width / 2.0 + clearance)
    x, y, yaw = 0.0, 0.0, heading
    worst, stopped = math.inf, 0
    for _ in range(cycles):
        xs = np.linspace(x - 1.0, x + 1.0, 101)
        c, s = math.cos(yaw), math.sin(yaw)
        noisy = np.stack([xs, wall_y + rng.normal(0.0, 0.01, xs.size)], axis=1)
        v, w, _ = safe_command(in_base(noisy, (x, y, yaw)), *asked, config)
        true_wall = np.stack([xs, np.full(xs.size, wall_y)], axis=1)
        worst = min(worst, footprint_clearance(in_base(true_wall, (x, y, yaw)), np.zeros((1, 3)))[0])
        stopped += v == 0.0 and w == 0.0
        x, y, yaw = arc_poses(v, w, 0.1, 0.1, 0.0)[-1] @ np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]) + \
            np.array([x, y, yaw])
    return worst, stopped, (x, y, yaw)


def corridor_below_a_door():
    """hard_18 of the hard set: a corridor 1.45 m wide entered from the room above through a door at x 1.6-2.4;
    two tiles on its south wall leave 0.495 m and 0.58 m to its north wall."""
    walls = [{"center": [4.915, 0.0], "size": [9.98, 0.15]}, {"center": [4.915, 3.0], "size": [9.98, 0.15]},
             {"center": [0.0, 1.5], "size": [3.0, 0.15], "yaw": math.pi / 2},
             {"center": [9.83, 1.5], "size": [3.0, 0.15], "yaw": math.pi / 2},
             {"center": [0.795, 1.6], "size": [1.589, 0.15]}, {"center": [6.123, 1.6], "size": [7.425, 0.15]}]
    tiles = [{"center": [3.63, 0.563], "size": [0.5, 0.935]}, {"center": [5.183, 0.52], "size": [0.5, 0.85]}]
    return parse_world({"name": "strip", "robot": {"pose": [2.0, 1.9, -math.pi / 2]}, "walls": walls, "tiles": tiles})


@pytest.mark.parametrize("seed", [1, 2])
def test_a_strip_between_a_tile_and_a_wall_is_driven_in_its_middle_and_left_again(seed):
    """The plan kept to the strip's wall side (a tile's flat dearest band left the wall's cells the cheapest), the
    body came out of it 0.02 m off the wall, laser noise then hid every turn away from it, and the safety check's
    steer toward the wall, taken cycle after cycle, pressed it on: five hard worlds ended `stuck` this way."""
    status, seconds, touches = drive(corridor_below_a_door(), (6.0, 1.2), seed=seed)
    assert (status, touches) == (Status.SUCCEEDED, 0), seconds
    assert seconds < 40.0


def test_a_body_beside_a_wall_asked_to_turn_away_from_it_never_steers_toward_it():
    """Close beside a wall on its left (0.02 m, laser noise on it), asked to turn right: the rear swings toward the
    wall, so the asked turn is unsafe; a gentler right turn or straight on may be taken, a left steer never."""
    config, crawled = SafetyConfig(), 0
    for wall_y in (0.18, 0.185, 0.19):  # m from the centre line: the body's side is at 0.153
        for seed in range(3):
            rng = np.random.default_rng(seed)
            wall = np.array([[x, wall_y + rng.normal(0.0, 0.01)] for x in np.linspace(-0.6, 0.6, 61)])
            for w in (-0.2, -0.42, -0.8):
                v_safe, w_safe, limited = safe_command(wall, 0.19, w, config)
                assert limited and w_safe <= 0.0, (wall_y, seed, w, v_safe, w_safe)
                crawled += v_safe > 0.0
    assert crawled >= 18  # of 27: mostly it crawls on, turning away gently or going straight


def corridor_of_hard_1(spawn):
    """hard_1 of the hard set: a corridor 1.45 m wide; a tile on its south wall leaves 0.474 m to its north wall
    (x 3.19-3.69), and the robot stands at ``spawn`` (x, y, yaw)."""
    walls = [{"center": [4.6, 0.0], "size": [9.35, 0.15]}, {"center": [3.129, 1.6], "size": [2.942, 0.15]},
             {"center": [0.48, 1.6], "size": [0.959, 0.15]}, {"center": [5.301, 1.6], "size": [1.401, 0.15]},
             {"center": [0.0, 2.0], "size": [4.0, 0.15], "yaw": math.pi / 2},
             {"center": [6.5, 1.0], "size": [2.0, 0.15], "yaw": math.pi / 2},
             {"center": [3.0, 4.0], "size": [7.0, 0.15]},
             {"center": [4.6, 2.814], "size": [2.428, 0.15], "yaw": math.pi / 2}]
    return parse_world({"name": "strip", "robot": {"pose": list(spawn)}, "walls": walls,
                        "tiles": [{"center": [3.442, 0.573], "size": [0.5, 0.956]}]})


def test_a_body_that_entered_a_strip_angled_at_its_wall_gets_out_along_it():
    """hard_1 seed 2 and hard_11 seeds 1 and 2 (gain_weight 2.7, session 20) ended `stuck` this way: the plan kept
    0.04 m north of the strip's middle (the explorer's tile and wall cells), the body entered heading 0.15 rad into
    the wall 0.04 m off it, and the laser's noise along the wall (its nearest points 0.02-0.03 m in) refused every
    turn away: the crawl went straight on until it stood pressed 0.01 m off the wall. The safety check now takes
    hits on a surface at their neighbours' median range (sensing.smoothed_hits); before, the navigator aborted."""
    status, seconds, touches = drive(corridor_of_hard_1((3.6, 1.322, 2.99)), (2.62, 1.18), seed=1)
    assert (status, touches) == (Status.SUCCEEDED, 0), seconds
