"""Navigator core: grid graph, costmap layers, planner, safety check, controller and goal logic."""
import math
from pathlib import Path

import numpy as np
import pytest

from minitask5.common.gridgeom import GridGeometry, ray_cells, resample_nearest
from minitask5.common.gridgraph import cost_wave, path_back
from minitask5.maps import rasterize_tiles, rasterize_world
from minitask5.navigation.controller import follow
from minitask5.navigation.costmap import BAND_COST, INSCRIBED, LETHAL, NO_INFORMATION, Costmap, CostmapConfig
from minitask5.navigation.navigator import Navigator, NavigatorConfig, Status
from minitask5.navigation.planner import PlannerConfig, path_length, plan_path
from minitask5.navigation.safety import footprint_clearance, is_safe, safe_command
from minitask5.sim.drive import integrate_pose
from minitask5.world import load_world, parse_world

RES = 0.05


def room(walls=(), tiles=(), size=4.0):
    """A closed square room of side ``size`` m centred on the origin, plus inner walls (x, y, length, yaw)."""
    h = size / 2.0
    outer = [{"center": [0, h], "size": [size + 0.1, 0.1]}, {"center": [0, -h], "size": [size + 0.1, 0.1]},
             {"center": [h, 0], "size": [size + 0.1, 0.1], "yaw": math.pi / 2},
             {"center": [-h, 0], "size": [size + 0.1, 0.1], "yaw": math.pi / 2}]
    inner = [{"center": [x, y], "size": [length, 0.1], "yaw": yaw} for x, y, length, yaw in walls]
    world = parse_world({"name": "room", "robot": {"pose": [-1.5, 0.0, 0.0]}, "walls": outer + inner,
                         "tiles": [{"center": list(c), "size": [0.5, 0.5]} for c in tiles]})
    grid = rasterize_world(world, RES, margin=0.3)
    geometry = GridGeometry(RES, grid.origin[0], grid.origin[1], grid.width, grid.height)
    return world, grid, geometry


def costmap_of(grid, geometry, **config):
    costmap = Costmap(CostmapConfig(**config))
    costmap.set_static(grid.data, geometry)
    return costmap


# ----------------------------------------------------------------------------- grid helpers

def test_cost_wave_finds_the_shortest_path_around_a_blocked_column():
    price = np.ones((20, 20))
    price[2:20, 10] = np.inf  # a wall with a gap at rows 0-1
    costs = cost_wave(price, 1.0, (10, 2))
    cells = path_back(costs, price, 1.0, (10, 2), (10, 17))
    assert cells[0] == (10, 2) and cells[-1] == (10, 17)
    assert all(c[1] != 10 or c[0] < 2 for c in cells)
    assert costs[10, 17] == pytest.approx(8 * math.sqrt(2) + 1 + 7 * math.sqrt(2) + 2)  # octile, via the gap
    assert math.isinf(cost_wave(np.where(np.arange(20)[None, :] == 10, np.inf, 1.0) * np.ones((20, 1)),
                                1.0, (0, 0))[0, 19])


def test_a_path_over_open_floor_keeps_to_the_straight_line():
    """Of the many cheapest 8-connected paths over open floor, the one nearest the line from start to goal
    (no staircase, no diagonal run then a straight one)."""
    price = np.ones((30, 30))
    start, goal = (5, 2), (14, 27)  # 9 rows up over 25 columns
    cells = path_back(cost_wave(price, 0.05, start, stop_at=goal), price, 0.05, start, goal)
    off = [abs((r - start[0]) * 25 - (c - start[1]) * 9) / math.hypot(25, 9) for r, c in cells]
    assert len(cells) == 26 and max(off) < 1.0


def test_ray_cells_and_resampling():
    geometry = GridGeometry(0.1, 0.0, 0.0, 10, 10)
    rows, cols = ray_cells(geometry, np.array([0.05, 0.05]), np.array([[0.95, 0.05]]))
    assert rows.tolist() == [0] * 9 and cols.tolist() == list(range(9))  # end cell (col 9) excluded
    coarse = GridGeometry(0.2, 0.0, 0.0, 5, 5)
    data = np.arange(25, dtype=np.int8).reshape(5, 5)
    fine = resample_nearest(data, coarse, geometry, fill=-1)
    assert fine[0, 0] == 0 and fine[1, 1] == 0 and fine[2, 2] == 6 and fine[9, 9] == 24
    shifted = resample_nearest(data, coarse, GridGeometry(0.2, 0.6, 0.0, 5, 5), fill=-1)
    assert shifted[0, 0] == 3 and shifted[0, 2] == -1


# ----------------------------------------------------------------------------- costmap

def test_costmap_inflates_walls_marks_and_clears_laser_obstacles():
    _, grid, geometry = room()
    costmap = costmap_of(grid, geometry)
    cost = costmap.costs()
    wall_row, col = geometry.cell_of(0.0, 2.0)
    assert cost[wall_row, col] == LETHAL
    assert cost[geometry.cell_of(0.0, 2.0 - 0.05 - 0.15)] == INSCRIBED  # 0.15 m from the wall face
    assert 0 < cost[geometry.cell_of(0.0, 2.0 - 0.05 - 0.3)] < INSCRIBED
    assert cost[geometry.cell_of(0.0, 0.0)] == 0
    assert cost[geometry.cell_of(0.0, 2.3)] == NO_INFORMATION  # outside, beyond the inscribed radius
    assert cost[geometry.cell_of(0.0, 2.15)] == INSCRIBED  # unknown but next to the wall: closed
    costmap.update_scan(np.array([0.0, 0.0]), np.array([[1.0, 0.0]]), np.zeros((0, 2)))
    assert costmap.costs()[geometry.cell_of(1.0, 0.0)] == LETHAL
    costmap.update_scan(np.array([0.0, 0.0]), np.array([[1.5, 0.0]]), np.zeros((0, 2)))  # seen through
    assert costmap.costs()[geometry.cell_of(1.0, 0.0)] != LETHAL
    assert costmap.costs()[geometry.cell_of(1.5, 0.0)] == LETHAL
    costmap.clear_obstacles()
    assert costmap.costs()[geometry.cell_of(1.5, 0.0)] == cost[geometry.cell_of(1.5, 0.0)] < INSCRIBED


def test_keepout_is_lethal_closed_to_half_a_body_and_inflated_beyond_like_an_obstacle():
    _, grid, geometry = room()
    costmap = costmap_of(grid, geometry)
    keepout = np.zeros(geometry.shape, dtype=np.int8)
    r0, c0 = geometry.cell_of(0.75, -0.25)
    r1, c1 = geometry.cell_of(1.25, 0.25)
    keepout[r0:r1, c0:c1] = 100
    costmap.set_keepout(keepout, geometry)
    cost = costmap.costs()
    assert cost[geometry.cell_of(1.0, 0.0)] == LETHAL
    assert cost[geometry.cell_of(0.75 - 0.175, 0.0)] == INSCRIBED  # 0.175 m from the tile: closed
    edge_x = geometry.center_of(r0, c0)[0]  # the tile's westmost cells' centre
    beyond = [int(cost[geometry.cell_of(edge_x - d, 0.0)]) for d in (0.25, 0.3, 0.35, 0.4)]  # to cell centres
    assert BAND_COST > beyond[0] > beyond[1] > beyond[2] > beyond[3] > 0  # dear next to the limit, then cheaper
    config = costmap.config  # as an obstacle's inflation beyond robot_radius, from tile_clearance
    assert beyond[0] == int(252 * math.exp(-config.cost_scaling_factor * (0.25 - config.tile_clearance)))


def test_a_costmap_that_lived_through_changes_costs_as_one_made_from_its_final_layers():
    """The keepout's inflation is kept while the tiles stay and the driven cells are added one by one: after any
    history of maps (some grown), tiles, driven cells and scans, the costs and the tiles' hard limit are those of a
    costmap given the final layers at once; so are the cells closed to the robot's centre, which the navigator
    reads along its plan from the layers alone while the combined grid is out of date."""
    rng = np.random.default_rng(4)
    for _ in range(15):
        lived, geometry = Costmap(), GridGeometry(RES, -2.0, -2.0, 80, 70)
        static = keepout = None
        for step in range(40):
            action = int(rng.integers(0, 5)) if step else 0
            if action == 0:
                if rng.random() < 0.3:
                    geometry = GridGeometry(RES, geometry.origin_x - RES * int(rng.integers(0, 3)), geometry.origin_y,
                                            geometry.width + 3, geometry.height + 2)
                static = np.where(rng.random(geometry.shape) < 0.03, 100,
                                  np.where(rng.random(geometry.shape) < 0.2, -1, 0)).astype(np.int8)
                lived.set_static(static, geometry)
            elif action == 1:
                keepout = np.zeros(geometry.shape, dtype=np.int8)
                for _ in range(int(rng.integers(0, 3))):
                    r, c = int(rng.integers(0, geometry.height - 8)), int(rng.integers(0, geometry.width - 8))
                    keepout[r:r + int(rng.integers(1, 8)), c:c + int(rng.integers(1, 8))] = 100
                lived.set_keepout(keepout, geometry)
            elif action in (2, 3):
                for x, y in rng.uniform(-2.2, 2.2, (5, 2)):
                    lived.add_driven(x, y)
            else:
                origin = rng.uniform(-1, 1, 2)
                lived.update_scan(origin, origin + rng.uniform(-2, 2, (30, 2)), np.zeros((0, 2)))
            made = Costmap()
            for x, y in lived.driven:
                made.driven.append((x, y))
            made.set_static(static, geometry)
            made.obstacles = lived.obstacles.copy()
            if keepout is not None:
                made.set_keepout(keepout, lived._keepout_geometry)
            rows, cols = np.indices(geometry.shape).reshape(2, -1)
            closed = lived.closed_at(rows, cols)  # from the layers alone where the combined grid is stale
            want = made.costs(traps=False).ravel()
            assert np.array_equal(closed, (want >= INSCRIBED) & (want != NO_INFORMATION))
            assert np.array_equal(lived.costs(), made.costs())
            assert np.array_equal(lived._tile_band, made._tile_band)


# ----------------------------------------------------------------------------- planner

def test_planner_goes_around_a_wall_on_the_shortest_side():
    _, grid, geometry = room(walls=[(0.3, 0.0, 2.6, math.pi / 2)])  # wall x = 0.3, y in [-1.3, 1.3]
    plan = plan_path(costmap_of(grid, geometry).costs(), geometry, (-1.0, 0.5), (1.0, 0.5))
    assert plan.path is not None
    assert plan.path[:, 1].max() > 1.3 + 0.18  # passes north of the wall end, clear of it
    assert plan.path[:, 1].min() > -0.5  # not the long way round
    assert 3.0 < path_length(plan.path) < 4.5
    assert plan.path[0].tolist() == [-1.0, 0.5] and plan.path[-1].tolist() == [1.0, 0.5]


def test_planner_honours_inflation_and_keepout():
    world, grid, geometry = room(tiles=[(0.0, 0.0)])
    costmap = costmap_of(grid, geometry)
    tiles = rasterize_tiles(world, RES)
    costmap.set_keepout(tiles.data, GridGeometry(RES, tiles.origin[0], tiles.origin[1], tiles.width, tiles.height))
    plan = plan_path(costmap.costs(), geometry, (-1.5, 0.0), (1.5, 0.0))
    assert plan.path is not None
    clearance = np.min(np.maximum(np.abs(plan.path[:, 0]), np.abs(plan.path[:, 1])))
    assert clearance >= 0.25 + 0.27 - RES  # the centre stays a swept radius off the tile's edge
    walls = np.min(2.0 - 0.05 - np.abs(plan.path[1:-1]))
    assert walls >= 0.18
    plain = plan_path(costmap_of(grid, geometry).costs(), geometry, (-1.5, 0.0), (1.5, 0.0))
    assert np.max(np.abs(plain.path[:, 1])) < 0.05  # without the tile: straight through


def test_planner_reports_no_path_to_an_enclosed_goal_and_inside_a_wall():
    _, grid, geometry = room(walls=[(1.0, 0.6, 1.3, 0.0), (1.0, -0.6, 1.3, 0.0),
                                    (0.4, 0.0, 1.3, math.pi / 2), (1.6, 0.0, 1.3, math.pi / 2)])
    cost = costmap_of(grid, geometry).costs()
    enclosed = plan_path(cost, geometry, (-1.5, 0.0), (1.0, 0.0))
    assert enclosed.path is None and "not connected" in enclosed.reason
    in_wall = plan_path(cost, geometry, (-1.5, 0.0), (0.0, 1.99), PlannerConfig(goal_search_radius=0.2))
    assert in_wall.path is None and "obstacle" in in_wall.reason
    near_wall = plan_path(cost, geometry, (-1.5, 0.0), (-1.0, 1.8))  # in inscribed space: moved
    assert near_wall.path is not None and near_wall.goal_used[1] < 1.8


def test_planner_lets_a_robot_near_a_wall_escape_and_treats_unknown_as_configured():
    _, grid, geometry = room()
    cost = costmap_of(grid, geometry).costs()
    assert cost[geometry.cell_of(0.0, 1.8)] == INSCRIBED
    assert plan_path(cost, geometry, (0.0, 1.8), (0.0, 0.0)).path is not None
    data = grid.data.copy()
    col = geometry.cell_of(0.5, 0.0)[1]
    data[:, col:col + 2][data[:, col:col + 2] == 0] = -1  # an unknown band across the whole room
    unknown = costmap_of(type(grid)(data, RES, grid.origin), geometry).costs()
    assert plan_path(unknown, geometry, (-1.5, 0), (1.5, 0), PlannerConfig(allow_unknown=True)).path is not None
    closed = plan_path(unknown, geometry, (-1.5, 0), (1.5, 0), PlannerConfig(allow_unknown=False))
    assert closed.path is None and "not connected" in closed.reason


# ----------------------------------------------------------------------------- safety and controller

def test_safety_stops_before_a_point_ahead_but_allows_turning_away():
    wall_ahead = np.array([[0.15, y] for y in np.linspace(-0.3, 0.3, 13)])
    assert not is_safe(wall_ahead, 0.2, 0.0)
    v, w, limited = safe_command(wall_ahead, 0.2, 0.0)
    assert (v, w, limited) == (0.0, 0.0, True)
    assert is_safe(np.array([[1.5, 0.0]]), 0.2, 0.0)
    beside = np.array([[-0.1, 0.4]])
    assert is_safe(beside, 0.0, 1.0)  # 0.4 m to the side is outside the swept radius (0.26 m)
    behind = np.array([[-0.3, 0.0]])
    assert not is_safe(behind, -0.1, 0.0) and is_safe(behind, 0.1, 0.0)


def test_controller_tracks_a_path_in_a_kinematic_loop():
    path = np.array([[x, 0.5 * math.sin(x)] for x in np.linspace(0.0, 4.0, 81)])
    x, y, yaw, index, dt = 0.0, -0.2, 0.5, 0, 0.1
    worst = 0.0
    for _ in range(400):
        index = int(np.argmin(np.hypot(path[index:index + 40, 0] - x, path[index:index + 40, 1] - y))) + index
        remaining = float(np.sum(np.linalg.norm(np.diff(path[index:], axis=0), axis=1)))
        if math.hypot(path[-1, 0] - x, path[-1, 1] - y) < 0.1:
            break
        v, w = follow(path, (x, y, yaw), index, clearance=2.0, remaining=remaining)
        assert 0.0 <= v <= 0.26 and abs(w) <= 1.82
        x, y, yaw = integrate_pose(x, y, yaw, v, w, dt)
        if x > 0.5:
            worst = max(worst, float(np.min(np.hypot(path[:, 0] - x, path[:, 1] - y))))
    assert math.hypot(path[-1, 0] - x, path[-1, 1] - y) < 0.1
    assert worst < 0.08


def test_navigator_reaches_a_goal_with_a_simple_kinematic_robot():
    _, grid, geometry = room(walls=[(0.3, 0.0, 2.6, math.pi / 2)])
    messages = []
    nav = Navigator(costmap_of(grid, geometry), NavigatorConfig(), log=messages.append)
    nav.set_goal(1.0, 0.5, 0.0, now=0.0)
    pose = (-1.0, 0.5, 0.0)
    status = Status.ACTIVE
    t = 0.0
    while t < 60.0 and status == Status.ACTIVE:
        out = nav.update(t, pose, np.zeros((0, 2)), clearance=3.0)
        status = out.status
        pose = integrate_pose(*pose, out.v, out.w, 0.1)
        t += 0.1
    assert status == Status.SUCCEEDED
    assert t < 30.0


def test_navigator_aborts_an_unreachable_goal_after_planner_patience():
    _, grid, geometry = room()
    messages = []
    nav = Navigator(costmap_of(grid, geometry), NavigatorConfig(planner_patience=2.0), log=messages.append)
    nav.set_goal(0.0, 2.2, 0.0, now=0.0)  # beyond the room's north wall
    t, out = 0.0, None
    while t < 20.0:
        out = nav.update(t, (-1.5, 0.0, 0.0), np.zeros((0, 2)), clearance=3.0)
        if out.status != Status.ACTIVE:
            break
        t += 0.1
    assert out.status == Status.ABORTED and "no valid plan" in out.message
    assert 4.0 <= t <= 5.0  # patience, one clearing of the laser marks, patience again
    assert any("cannot plan" in m for m in messages)


def navigator_with_a_goal_across_the_room():
    """A navigator (10 s progress timeout) driving from (-1.5, 0) to (1.5, 0) in the empty room; its log lines."""
    _, grid, geometry = room()
    messages = []
    nav = Navigator(costmap_of(grid, geometry), NavigatorConfig(progress_timeout=10.0), log=messages.append)
    nav.set_goal(1.5, 0.0, 0.0, now=0.0)
    return nav, messages


def test_navigator_recovers_then_aborts_when_it_cannot_move():
    nav, messages = navigator_with_a_goal_across_the_room()
    t, out, pose = 0.0, None, (-1.5, 0.0, 0.0)
    while t < 60.0:
        out = nav.update(t, pose, np.zeros((0, 2)), clearance=3.0)  # the robot never moves: wheels stuck
        if out.status != Status.ACTIVE:
            break
        t += 0.1
    assert out.status == Status.ABORTED and "no progress" in out.message
    assert any("recovery: rotate" in m for m in messages) and any("recovery: backoff" in m for m in messages)


def test_a_goal_interrupted_and_sent_again_goes_on_recovering_and_aborts_in_the_end():
    """The explorer's obstacle avoidance cancelled and resent a wedged robot's goal every few seconds: each resend
    began again at the first recovery, and the robot rotated for good. A resend soon after the cancel goes on."""
    nav, messages = navigator_with_a_goal_across_the_room()
    t, out, pose = 0.0, None, (-1.5, 0.0, 0.0)
    while t < 60.0:
        if t > 0.0 and round(t * 10) % 40 == 0:  # every 4 s: cancelled, and sent again 0.5 s later
            nav.cancel(t)
            t += 0.5
            nav.set_goal(1.52, 0.0, 0.0, now=t)
        out = nav.update(t, pose, np.zeros((0, 2)), clearance=3.0)  # the robot never moves
        if out.status != Status.ACTIVE:
            break
        t += 0.1
    assert out.status == Status.ABORTED and "no progress" in out.message and t < 30.0
    assert any("recovery: backoff" in m for m in messages)
    nav.cancel(t)
    nav.set_goal(-1.0, 1.0, 0.0, now=t + 0.5)  # another goal starts afresh
    assert nav.goal.recoveries_done == [] and nav.goal.progress_at == t + 0.5


def test_a_spot_where_the_robot_was_stuck_is_planned_round_until_its_trap_time_is_over():
    _, grid, geometry = room()
    messages = []
    costmap = costmap_of(grid, geometry)
    nav = Navigator(costmap, NavigatorConfig(progress_timeout=10.0, trap_time=60.0), log=messages.append)
    nav.set_goal(1.5, 0.0, 0.0, now=0.0)
    t, out, pose = 0.0, None, (0.0, 0.0, 0.0)
    while t < 60.0:
        out = nav.update(t, pose, np.zeros((0, 2)), clearance=3.0)  # wedged: it never moves
        if out.status != Status.ACTIVE:
            break
        t += 0.1
    assert out.status == Status.ABORTED
    assert any("(0.00, 0.00) closed to plans for 60 s" in m for m in messages), messages
    assert costmap.costs()[geometry.cell_of(0.0, 0.0)] == INSCRIBED
    through = plan_path(costmap.costs(), geometry, (-1.5, 0.0), (1.5, 0.0))
    assert through.path is not None  # the way goes round the spot, not through it
    assert np.min(np.hypot(through.path[:, 0], through.path[:, 1])) > 0.1
    escape = plan_path(costmap.costs(), geometry, (0.0, 0.0), (-1.5, 0.0))
    assert escape.path is not None  # a robot standing in the spot can still plan its way out
    nav.update(t + 61.0, pose, np.zeros((0, 2)), clearance=3.0)
    assert costmap.costs()[geometry.cell_of(0.0, 0.0)] < INSCRIBED  # reopened


def test_a_trapped_spot_on_the_only_way_out_does_not_wall_the_robot_in():
    """Training world, seed 1: the robot went on into a dead end past the spot where a goal had failed; the trap
    closed that spot, the only way back, and every plan failed as not connected for the trap's 120 s."""
    _, grid, geometry = room(walls=[(-0.75, 0.35, 2.5, 0.0), (-0.75, -0.35, 2.5, 0.0)])  # a 0.6 m dead end
    costmap = costmap_of(grid, geometry)
    costmap.add_trap(-0.5, 0.0, until=120.0)  # across the corridor, 1 m from the robot: beyond its escape radius
    assert plan_path(costmap.costs(), geometry, (-1.5, 0.0), (1.5, 0.0)).path is None
    nav = Navigator(costmap, NavigatorConfig())
    nav.set_goal(1.5, 0.0, 0.0, now=0.0)
    out = nav.update(0.0, (-1.5, 0.0, 0.0), np.zeros((0, 2)), clearance=3.0)
    assert out.status == Status.ACTIVE and nav.last_plan.path is not None, nav.last_plan.reason
    assert not nav._blocked(nav.goal)  # crossing the trap is no block: no replanning every cycle


def test_navigator_aborts_when_it_reaches_the_goal_but_cannot_turn_to_its_heading():
    _, grid, geometry = room()
    nav = Navigator(costmap_of(grid, geometry), NavigatorConfig(progress_timeout=10.0))
    nav.set_goal(-1.5, 0.0, math.pi, now=0.0)
    walls = np.array([[0.12, 0.19], [0.12, -0.19], [-0.1, 0.2], [-0.1, -0.2], [0.1, 0.0], [-0.23, 0.0]])  # boxed in
    t, out = 0.0, None
    while t < 30.0:
        out = nav.update(t, (-1.5, 0.0, 0.0), walls, clearance=0.2)
        if out.status != Status.ACTIVE:
            break
        assert (out.v, out.w) == (0.0, 0.0)
        t += 0.1
    assert out.status == Status.ABORTED and "cannot turn to its heading" in out.message
    assert 4.9 <= t <= 5.5


def test_navigator_turns_the_long_way_round_when_the_short_way_is_blocked():
    _, grid, geometry = room()
    nav = Navigator(costmap_of(grid, geometry), NavigatorConfig(progress_timeout=10.0))
    nav.set_goal(-1.5, 0.0, -2.0, now=0.0)  # the short way is a right turn of 2 rad
    # a post 0.25 m away at 120 deg (behind the left side): only the back corners reach that far out, and
    # turning right 2 rad swings the back-left one through it; turning left 4.3 rad misses it
    box = np.array([[0.25 * math.cos(math.radians(a)), 0.25 * math.sin(math.radians(a))] for a in (118, 120, 122)])
    t, yaw, out = 0.0, 0.0, None
    while t < 30.0:
        points = in_base(box, (0.0, 0.0, yaw))  # fixed in the map round the start
        out = nav.update(t, (-1.5, 0.0, yaw), points, clearance=0.2)
        if out.status != Status.ACTIVE:
            break
        yaw = math.atan2(math.sin(yaw + out.w * 0.1), math.cos(yaw + out.w * 0.1))
        t += 0.1
    assert out.status == Status.SUCCEEDED, out.message
    assert abs(yaw - -2.0) < 0.3


def test_navigator_turns_the_long_way_round_only_when_it_is_clear_all_the_way():
    """hard_11 seed 3: the long way round (4-5 rad) was checked over its first second only and swept the body
    over a tile beside it; 88 long ways in 90 hard missions. A second post that the back corner meets 3.5 rad
    into the long way: the body does not set off on it from there, and touches neither post whatever it does."""
    _, grid, geometry = room()
    nav = Navigator(costmap_of(grid, geometry), NavigatorConfig(progress_timeout=10.0))
    nav.set_goal(-1.5, 0.0, -2.0, now=0.0)
    posts = [(0.25, a) for a in (118, 120, 122)] + [(0.26, a) for a in (58, 60, 62)]
    box = np.array([[r * math.cos(math.radians(a)), r * math.sin(math.radians(a))] for r, a in posts])
    t, pose, turned_left, out = 0.0, (-1.5, 0.0, 0.0), 0.0, None
    while t < 30.0:
        x, y, yaw = pose
        points = in_base(box, (x + 1.5, y, yaw))  # the posts are fixed in the map round the start
        assert footprint_clearance(points, np.zeros((1, 3)))[0] > 0.0, (t, pose)
        out = nav.update(t, pose, points, clearance=0.2)
        if out.status != Status.ACTIVE:
            break
        pose = integrate_pose(*pose, out.v, out.w, 0.1)
        if t < 2.0:  # before the back-off that makes room (after it, the long way may be clear)
            turned_left = max(turned_left, math.atan2(math.sin(pose[2]), math.cos(pose[2])))
        t += 0.1
    assert turned_left < 0.5  # it did not set off the long way from where the second post lies in its sweep


def test_navigator_gives_up_a_heading_it_never_settles_on():
    _, grid, geometry = room()
    nav = Navigator(costmap_of(grid, geometry), NavigatorConfig(progress_timeout=10.0))
    nav.set_goal(-1.5, 0.0, 0.0, now=0.0)
    t, out, step = 0.0, None, 0
    while t < 60.0:
        yaw = 3.13 - 0.011 * step  # creeping toward the heading: progress now and then, never arriving in time
        out = nav.update(t, (-1.5, 0.0, yaw), np.zeros((0, 2)), clearance=1.0)
        if out.status != Status.ACTIVE:
            break
        t, step = t + 0.1, step + 1
    assert out.status == Status.ABORTED and "did not settle on its heading" in out.message
    assert 19.9 <= t <= 21.0


def test_recovery_creeps_forward_where_the_way_back_is_blocked():
    _, grid, geometry = room()
    messages = []
    nav = Navigator(costmap_of(grid, geometry), NavigatorConfig(progress_timeout=10.0), log=messages.append)
    nav.set_goal(1.5, 0.0, 0.0, now=0.0)
    behind = np.array([[-0.25, y] for y in np.linspace(-0.15, 0.15, 7)])  # something right behind the body
    t, pose, outputs = 0.0, (-1.5, 0.0, 0.0), []
    while t < 30.0:
        out = nav.update(t, pose, behind, clearance=3.0)  # the wheels slip: the robot never moves
        outputs.append(out)
        if out.status != Status.ACTIVE:
            break
        t += 0.1
    recovering = [o for o in outputs if o.message.startswith("recovery: ") and o.message != "recovery: rotating"]
    assert recovering and all(o.message == "recovery: creeping forward" and o.v > 0 for o in recovering)


def test_navigator_backs_along_the_path_where_there_is_no_room_to_turn():
    # a 0.5 m wide corridor from x = -1 to 1: the waffle (turning circle 0.26 m) cannot turn round in it
    _, grid, geometry = room(walls=[(0.0, 0.3, 2.0, 0.0), (0.0, -0.3, 2.0, 0.0)])
    faces = np.array([[x, y] for x in np.arange(-1.0, 1.0, 0.02) for y in (0.25, -0.25)])
    messages = []
    nav = Navigator(costmap_of(grid, geometry), NavigatorConfig(), log=messages.append)
    nav.set_goal(-1.5, 0.0, math.pi, now=0.0)
    t, pose, status, reversed_ = 0.0, (0.5, 0.0, 0.0), Status.ACTIVE, 0
    while t < 60.0 and status == Status.ACTIVE:
        body = in_base(faces, pose)
        out = nav.update(t, pose, body, clearance=3.0)
        status, reversed_ = out.status, reversed_ + (out.v < 0)
        pose = integrate_pose(*pose, out.v, out.w, 0.1)
        assert abs(pose[1]) < 0.25 - 0.14 or pose[0] < -1.0  # the body never touches a corridor wall
        t += 0.1
    assert status == Status.SUCCEEDED, (status, pose, messages[-3:])
    assert reversed_ > 10 and any("reversing" in m for m in messages)


def in_base(points, pose):
    """``points`` (N, 2, map frame, m) in the base_footprint frame of a robot at ``pose`` (x, y, yaw)."""
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    dx, dy = points[:, 0] - x, points[:, 1] - y
    return np.stack([c * dx + s * dy, -s * dx + c * dy], axis=1)


def wall_faces(world, step=0.02):
    """Points (N, 2, map frame, m) every ``step`` m along the edges of ``world``'s walls, tiles and boxes."""
    points = []
    for thing in list(world.walls) + list(world.tiles) + list(world.objects) + list(world.obstacles):
        if not hasattr(thing.footprint, "edges"):
            continue
        for a, b in thing.footprint.edges():
            n = max(2, int(np.hypot(*(b - a)) / step))
            points += [a + (b - a) * k / n for k in range(n)]
    return np.array(points)


def drive_among_faces(world, start, goal, limit, there=lambda pose: False):
    """Drive the navigator from ``start`` to ``goal`` (x, y, yaw; m, rad) for at most ``limit`` s of sim time,
    or until ``there(pose)``, with every face of ``world`` in sight, asserting the body never touches one;
    (status, s, pose, messages, cycles spent turning on an arc)."""
    grid = rasterize_world(world, RES, margin=0.3)
    geometry = GridGeometry(RES, grid.origin[0], grid.origin[1], grid.width, grid.height)
    faces = wall_faces(world)
    messages = []
    nav = Navigator(costmap_of(grid, geometry), NavigatorConfig(), log=messages.append)
    nav.set_goal(*goal, now=0.0)
    t, pose, status, arcs = 0.0, start, Status.ACTIVE, 0
    while t < limit and status == Status.ACTIVE and not there(pose):
        body = in_base(faces, pose)
        assert footprint_clearance(body, np.zeros((1, 3)))[0] > 0.0, pose  # never touching anything
        out = nav.update(t, pose, body, clearance=3.0)
        status, arcs = out.status, arcs + out.message.startswith("turning on an arc")
        pose = integrate_pose(*pose, out.v, out.w, 0.1)
        t += 0.1
    return status, t, pose, messages, arcs


def test_beside_a_wall_s_end_where_it_cannot_turn_on_the_spot_the_navigator_turns_on_arcs():
    # scenario_retry: heading north 0.27 m east of the jamb's face, level with its end: turning on the spot swings
    # a rear corner into the jamb; the goal lies east-south-east (it stood wedged here for 60 s in a mission)
    world = load_world(Path(__file__).resolve().parents[1] / "data" / "worlds" / "scenario_retry.yaml")
    status, t, pose, messages, arcs = drive_among_faces(world, (1.97, 1.50, math.pi / 2), (2.38, 1.33, -0.36), 30.0)
    assert status == Status.SUCCEEDED and t < 10.0, (status, t, pose, messages)
    assert arcs > 0 and not any("recovery" in m for m in messages)


def test_at_its_goal_where_it_cannot_turn_on_the_spot_to_the_heading_the_navigator_turns_on_arcs():
    # scenario_retry, beside the jamb's end: a view goal whose heading the body could not turn to there (the
    # goal was aborted "at the goal but cannot turn to its heading", then the robot stood wedged for 41 s)
    world = load_world(Path(__file__).resolve().parents[1] / "data" / "worlds" / "scenario_retry.yaml")
    status, t, pose, messages, arcs = drive_among_faces(world, (1.94, 1.39, math.pi / 2), (1.98, 1.38, -0.47), 30.0)
    assert status == Status.SUCCEEDED and t < 10.0, (status, t, pose, messages)
    assert arcs > 0


def test_at_a_gap_s_mouth_with_the_nose_under_a_box_s_corner_the_navigator_turns_on_arcs():
    # the training world: below the green box, bound north-east through the 0.5 m gap between the box and the
    # wall east of it; the robot reached the gap's mouth with its nose under the box's corner, where every way
    # ahead and every turn on the spot was blocked, and the goal was given up after both recoveries
    world = load_world(Path(__file__).resolve().parents[2] / "worlds" / "comp4034_training.yaml")
    status, t, pose, messages, arcs = drive_among_faces(
        world, (-1.72, -3.96, -0.14), (0.83, 3.43, -1.0), 60.0, there=lambda pose: pose[1] > -3.0)
    assert status == Status.ACTIVE and pose[1] > -3.0 and pose[0] > -1.116, (status, t, pose, messages)
    assert arcs > 0  # north of the box, through the east gap


def test_the_first_goals_can_be_doomed_to_an_abort_whatever_the_share():
    from minitask5.navigation.faults import NavFaultConfig, NavFaults

    faults = NavFaults(NavFaultConfig(abort_first=2, abort_after=3.0), np.random.default_rng(0))
    due = []
    for start in (0.0, 10.0, 20.0):
        faults.goal_accepted(start)
        due.append((faults.abort_due(start + 2.9), faults.abort_due(start + 3.0)))
        faults.goal_ended()
    assert due == [(False, True), (False, True), (False, False)] and faults.aborted == 2
    far_only = NavFaults(NavFaultConfig(abort_first=1, abort_after=0.0, abort_min_distance=1.5),
                         np.random.default_rng(0))
    doomed = []
    for distance in (0.4, 2.0, 3.0):
        far_only.goal_accepted(0.0, distance)
        doomed.append(far_only.abort_due(0.0))
        far_only.goal_ended()
    assert doomed == [False, True, False]  # the near one does not count
    replaced = NavFaults(NavFaultConfig(abort_first=1, abort_after=1.0, abort_min_distance=1.0),
                         np.random.default_rng(0))
    replaced.goal_accepted(0.0, 2.0)  # a far goal the explorer replaces before its abort is due
    assert not replaced.abort_due(0.5)
    replaced.goal_accepted(0.5, 1.5)  # so the next far one is doomed in its place
    assert [replaced.abort_due(t) for t in (1.4, 1.5, 1.6)] == [False, True, False]
    replaced.goal_ended()
    replaced.goal_accepted(3.0, 2.0)
    assert not replaced.abort_due(9.0) and replaced.aborted == 1


@pytest.mark.parametrize("offset", [0.0, 0.013, 0.025, 0.038])
def test_a_straight_passage_of_045_m_is_open_to_plans_however_its_walls_fall_on_the_cells(offset):
    """Issue 15: the waffle is 0.306 m wide, so a 0.45 m passage is passable; a 0.18 m circle round the centre
    (the old robot_radius) closed it whenever its walls fell badly on the 0.05 m grid."""
    from minitask5.explorer.model import ModelConfig, WorldModel
    from minitask5.mapping.occupancy import GridConfig

    south, north = -0.225 + offset, 0.225 + offset  # the passage's faces (m), 0.45 m apart, 1 m long
    walls = [{"center": [0.0, (north + 2.0) / 2], "size": [1.0, 2.0 - north]},
             {"center": [0.0, (south - 2.0) / 2], "size": [1.0, 2.0 + south]},
             {"center": [0, 2.05], "size": [4.2, 0.1]}, {"center": [0, -2.05], "size": [4.2, 0.1]},
             {"center": [2.05, 0], "size": [4.2, 0.1], "yaw": math.pi / 2},
             {"center": [-2.05, 0], "size": [4.2, 0.1], "yaw": math.pi / 2}]
    world = parse_world({"name": "passage", "robot": {"pose": [-1.5, 0.0, 0.0]}, "walls": walls})
    grid = rasterize_world(world, RES, margin=0.3)
    geometry = GridGeometry(RES, grid.origin[0], grid.origin[1], grid.width, grid.height)
    plan = plan_path(costmap_of(grid, geometry).costs(), geometry, (-1.5, 0.0), (1.5, 0.0))
    assert plan.path is not None, offset
    inside = plan.path[np.abs(plan.path[:, 0]) < 0.45]
    assert np.all((inside[:, 1] - south > 0.15) & (north - inside[:, 1] > 0.15))  # the body's half width off
    model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(-2.5, -2.5, 2.5, 2.5))))
    model.seed_map(grid)
    costs, _, _ = model._path_costs((-1.5, 0.0, 0.0))
    assert np.isfinite(costs[model.grid.geometry.cell_of(1.5, 0.0)]), offset  # the explorer calls it reachable


def test_a_passage_that_laser_noise_opens_and_closes_is_kept_to_and_driven_through():
    """hard_15 seed 1: a 0.47 m door beside a tile; the wall end's mark fell one cell into it every other scan
    (noise across a cell edge), which closed the door to plans; the plan through it and the one round by the
    far door (three times as long) took turns, the robot turned to and fro between them for 400 s and the
    mission ran out of time. A plan closed only by such narrowed cells is kept while it is the cheaper."""
    y_end = 1.52  # the inner wall runs from y = -1.2 to here: a 0.43 m door to the north wall, 0.75 m below
    _, grid, geometry = room(walls=[(0.0, (y_end - 1.2) / 2, y_end + 1.2, math.pi / 2)])
    costmap = costmap_of(grid, geometry)
    mark = geometry.cell_of(0.0, y_end + 0.05)  # one cell into the door beside the wall's end
    messages = []
    nav = Navigator(costmap, NavigatorConfig(), log=messages.append)
    nav.set_goal(-0.8, 1.0, math.pi, now=0.0)
    pose, t, status, lowest = (0.8, 1.0, math.pi), 0.0, Status.ACTIVE, math.inf
    while t < 60.0 and status == Status.ACTIVE:
        costmap.obstacles[mark] = int(t) % 2 == 1  # the mark on every other second
        costmap._cost = None
        out = nav.update(t, pose, np.zeros((0, 2)), clearance=3.0)
        status = out.status
        pose = integrate_pose(*pose, out.v, out.w, 0.1)
        lowest = min(lowest, pose[1])
        t += 0.1
    assert status == Status.SUCCEEDED and t < 15.0
    assert lowest > 0.8  # never set off for the far door
    assert messages.count("navigator: the way ahead narrowed; keeping to it (the way round costs more)") == 1


def test_a_plan_is_not_kept_through_a_tile_s_hard_limit_nor_a_trapped_spot():
    _, grid, geometry = room(walls=[(0.0, 0.0, 1.8, math.pi / 2)])  # a wall from y = -0.9 to 0.9: two doors
    for close in ("tile", "trap"):
        costmap = costmap_of(grid, geometry)
        nav = Navigator(costmap, NavigatorConfig())
        nav.set_goal(-0.8, 1.3, 0.0, now=0.0)
        nav.update(0.0, (0.8, 1.3, math.pi), np.zeros((0, 2)), clearance=3.0)
        assert nav.goal.plan is not None and np.min(nav.goal.plan[:, 1]) > 0.8  # through the 1.05 m north door
        if close == "tile":
            tiles = np.zeros(geometry.shape, dtype=np.int8)
            row, col = geometry.cell_of(0.0, 1.45)
            tiles[row - 6:row + 6, col - 5:col + 5] = 100  # a tile in the door, 0.25 m to each side
            costmap.set_keepout(tiles, geometry)
        else:
            for y in (1.0, 1.25, 1.5, 1.75):  # spots closed across the door
                costmap.add_trap(0.0, y, until=100.0)
        nav.update(2.0, (0.7, 1.3, math.pi), np.zeros((0, 2)), clearance=3.0)
        assert not nav.goal.kept and np.min(nav.goal.plan[:, 1]) < -1.0, close  # round by the south door
