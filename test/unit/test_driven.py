"""Passing tiles: the body's half width plus 0.05 m is the hard limit, nearness beyond it costs, and where the
robot drove in it can drive out (minitask5.driven)."""
import numpy as np

from minitask5.driven import DRIVEN_TILE_CLEARANCE, TILE_CLEARANCE, driven_mask
from minitask5.explorer.model import ModelConfig, WorldModel
from minitask5.common.gridgeom import GridGeometry
from minitask5.maps import rasterize_tiles
from minitask5.mapping.occupancy import GridConfig
from minitask5.navigation.costmap import BAND_COST, INSCRIBED, LETHAL
from minitask5.navigation.planner import plan_path
from minitask5.robot import INSCRIBED_RADIUS

from test_navigation_core import RES, costmap_of, room

# A wall across the room at x = 0 from the south wall up to y = 0.95, and a tile against the north wall
# (y in [1.45, 1.95], rasterised a cell wider, from 1.40): a gap of 0.45 m on the grid between the wall's
# end and the tile, which the body (0.306 m wide) passes with 0.07 m to spare on each side.
WALL = (0.0, -0.5, 2.9, np.pi / 2)  # centre, length along y: y in [-1.95, 0.95]
TILE = (0.0, 1.7)
GAP_Y = 1.2  # m: the gap's middle on the grid
SWEPT = 0.27  # m: a clearance as large as the swept radius, as the keepout band was before issue 15
OLD_RADIUS = 0.18  # m: the circle the planners kept round the centre then (now INSCRIBED_RADIUS, 0.163 m)


def gap_world():
    world, grid, geometry = room(walls=[WALL], tiles=[TILE])
    tiles = rasterize_tiles(world, RES)
    return grid, geometry, tiles, GridGeometry(RES, tiles.origin[0], tiles.origin[1], tiles.width, tiles.height)


def test_the_driven_mask_marks_the_cells_the_centre_was_on_and_their_neighbours():
    geometry = GridGeometry(0.05, 0.0, 0.0, 20, 20)
    mask = driven_mask(geometry, [(0.52, 0.52), (5.0, 5.0)])  # the second lies outside the grid
    assert mask.sum() == 9 and mask[geometry.cell_of(0.52, 0.52)] and mask[geometry.cell_of(0.57, 0.47)]
    assert not driven_mask(geometry, []).any()


def test_a_gap_of_0_45_m_between_a_wall_and_a_tile_is_passable_at_a_price_and_half_a_body_off_the_tile():
    grid, geometry, tiles, tile_geometry = gap_world()
    costmap = costmap_of(grid, geometry)
    costmap.set_keepout(tiles.data, tile_geometry)
    cost = costmap.costs()
    across = [int(cost[geometry.cell_of(0.0, y)]) for y in np.arange(1.0, 1.45, RES)]
    assert 150 < min(across) < INSCRIBED  # open, and dear: near the tile's limit and the wall's
    assert cost[geometry.cell_of(0.0, 1.45 - TILE_CLEARANCE + 0.03)] >= INSCRIBED  # nearer than the limit: closed
    plan = plan_path(cost, geometry, (1.0, GAP_Y), (-1.0, GAP_Y))
    assert plan.path is not None
    near = plan.path[np.abs(plan.path[:, 0]) < 0.1]
    assert np.all(1.40 - near[:, 1] > TILE_CLEARANCE - RES / 2)  # the body's side keeps 0.05 m off the tile
    assert np.all(near[:, 1] - 0.95 > INSCRIBED_RADIUS - RES / 2)  # and the wall its robot_radius


def test_with_the_swept_radius_as_the_limit_the_gap_is_closed_and_the_explorer_agrees():
    grid, geometry, tiles, tile_geometry = gap_world()
    closed = costmap_of(grid, geometry, tile_clearance=SWEPT, robot_radius=OLD_RADIUS)
    closed.set_keepout(tiles.data, tile_geometry)
    assert plan_path(closed.costs(), geometry, (1.0, GAP_Y), (-1.0, GAP_Y)).path is None
    model = explorer_model(grid, tiles, tile_geometry, tile_clearance=SWEPT, robot_radius=OLD_RADIUS)
    assert not model._drivable()[model.grid.geometry.cell_of(0.0, GAP_Y)]
    drivable = explorer_model(grid, tiles, tile_geometry)._drivable()
    assert any(drivable[model.grid.geometry.cell_of(0.0, y)] for y in np.arange(1.0, 1.45, RES))


def test_the_navigator_plans_back_through_a_gap_it_drove_through_but_never_over_the_tile(clearance=SWEPT):
    grid, geometry, tiles, tile_geometry = gap_world()
    closed = costmap_of(grid, geometry, tile_clearance=clearance, robot_radius=OLD_RADIUS)
    closed.set_keepout(tiles.data, tile_geometry)
    assert plan_path(closed.costs(), geometry, (1.0, GAP_Y), (-1.0, GAP_Y)).path is None  # the limit closes it
    costmap = costmap_of(grid, geometry, tile_clearance=clearance, robot_radius=OLD_RADIUS)
    costmap.set_keepout(tiles.data, tile_geometry)
    for x in np.arange(-1.0, 1.01, 0.02):  # it drove through before the tile was seen
        costmap.add_driven(float(x), GAP_Y)
    cost = costmap.costs()
    assert cost[geometry.cell_of(0.0, GAP_Y)] == BAND_COST
    assert cost[geometry.cell_of(0.0, 1.7)] == LETHAL  # the tile never yields
    assert cost[geometry.cell_of(0.0, 1.45 - DRIVEN_TILE_CLEARANCE + 0.06)] >= INSCRIBED  # nor too near it
    back = plan_path(cost, geometry, (1.0, GAP_Y), (-1.0, GAP_Y))
    assert back.path is not None
    near = back.path[np.abs(back.path[:, 0]) < 0.1]
    assert np.all(1.45 - near[:, 1] > DRIVEN_TILE_CLEARANCE - RES)  # the centre kept half a body off the tile


def explorer_model(grid, tiles, tile_geometry, **config):
    model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(-2, -2, 2, 2)), **config))
    model.seed_map(grid)
    model.keepout.mask = lambda: _resampled(tiles.data, tile_geometry, model.grid.geometry)
    return model


def test_the_explorer_counts_a_gap_it_drove_through_as_drivable():
    grid, geometry, tiles, tile_geometry = gap_world()
    model = explorer_model(grid, tiles, tile_geometry, tile_clearance=SWEPT)
    cell = model.grid.geometry.cell_of(0.0, GAP_Y)
    assert not model._drivable()[cell]
    for x in np.arange(-1.0, 1.01, 0.02):
        model.add_pose((float(x), GAP_Y, 0.0))
    assert model._drivable()[cell]
    assert not model._drivable()[model.grid.geometry.cell_of(0.0, 1.7)]


def _resampled(data, source, target):
    from minitask5.common.gridgeom import resample_nearest

    return resample_nearest(data, source, target, 0) >= 100


def test_the_published_keepout_is_grown_for_move_base_but_not_across_the_way_the_robot_came():
    """move_base keeps the footprint's edge off a lethal cell's centre only: grown by the margin, a body kept off
    the grown cells keeps clear of the tile's own cells. Round a robot that drove in near a tile before it was
    seen, grown cells would put its footprint in collision (move_base stuck in passages_6): not there."""
    from minitask5.driven import grown_keepout

    tiles = np.zeros((20, 20), dtype=bool)
    tiles[10, 10] = True
    none = np.zeros_like(tiles)
    assert np.array_equal(grown_keepout(tiles, 0.0, 0.05, none), tiles)
    grown = grown_keepout(tiles, 0.05, 0.05, none)
    assert np.count_nonzero(grown) == 5 and grown[10, 9] and grown[11, 10] and not grown[11, 11]  # 4-neighbours
    assert np.count_nonzero(grown_keepout(tiles, 0.075, 0.05, none)) == 9  # and the diagonals (0.071 m)
    driven = np.zeros_like(tiles)
    driven[10, 14] = True  # the centre passed 0.2 m east of the tile
    near_path = grown_keepout(tiles, 0.05, 0.05, driven)
    assert near_path[10, 10] and not near_path[10, 11]  # the tile stays; the grown cell toward the path yields
    assert near_path[10, 9]  # and the far side keeps its margin
    assert not grown_keepout(np.zeros_like(tiles), 0.05, 0.05, driven).any()
