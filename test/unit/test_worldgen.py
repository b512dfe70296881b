"""The seeded world generator: same seed, same world; valid, reachable, nothing overlapping."""
import math

import pytest

from minitask5.evaluation.oracle import OracleConfig, oracle_tour_length
from minitask5.evaluation.worldgen import generate_world, write_world
from minitask5.world import load_world


def footprint_radius(solid):
    return solid.radius if solid.radius is not None else math.hypot(*solid.size) / 2


@pytest.mark.parametrize("seed", [0, 3, 7])
def test_generated_worlds_are_valid_reachable_and_uncluttered(seed, tmp_path):
    world, data = generate_world(seed)
    assert len([o for o in world.objects if o.kind == "red"]) >= 1
    assert len([o for o in world.objects if o.kind == "green"]) >= 1
    assert len(world.tiles) >= 2
    assert any(o.id == "postbox" for o in world.obstacles)  # a blue thing that stands up
    assert oracle_tour_length(world, OracleConfig(body_radius=0.27)) is not None
    things = [(s.center, footprint_radius(s)) for s in world.obstacles + world.objects]
    things += [(t.center, math.hypot(*t.size) / 2) for t in world.tiles]
    things.append(((world.robot_pose.x, world.robot_pose.y), 0.3))
    for i, (a, ra) in enumerate(things):
        for b, rb in things[i + 1:]:
            assert math.hypot(a[0] - b[0], a[1] - b[1]) > ra + rb, (a, b)
    path = write_world(data, tmp_path / f"{world.name}.yaml")
    assert load_world(path).objects == world.objects  # the file round-trips


def test_the_same_seed_gives_the_same_world_and_another_seed_another():
    first = generate_world(1)[1]
    assert generate_world(1)[1] == first and generate_world(2)[1] != first


def test_passage_worlds_lay_a_tile_beside_a_door_jamb_leaving_half_a_metre_to_pass():
    from minitask5.evaluation.worldgen import STYLES

    world, _ = generate_world(2, "passages_2", STYLES["passages"])
    assert generate_world(2, "generated_2")[1]["tiles"] != [t for t in world.tiles]  # default worlds unchanged
    walls = [w for w in world.walls if w.height > 0]

    def gap_beside(tile):
        """Free floor (m) between the tile's edge and the jamb it leaves open (a wall end within 1 m of it)."""
        best = -math.inf
        for wall in walls:
            c, s = math.cos(wall.yaw), math.sin(wall.yaw)
            half = wall.size[0] / 2
            for end in (-half, half):
                ex, ey = wall.center[0] + c * end, wall.center[1] + s * end
                along = abs((tile.center[0] - ex) * c + (tile.center[1] - ey) * s) - tile.size[0] / 2
                across = abs(-(tile.center[0] - ex) * s + (tile.center[1] - ey) * c)
                if across < 0.5 and along < 1.0:
                    best = max(best, along)
        return best

    gaps = [gap_beside(t) for t in world.tiles]
    assert any(0.45 <= g <= 0.65 for g in gaps), gaps
    assert oracle_tour_length(world, OracleConfig(body_radius=0.27)) is not None


@pytest.mark.parametrize("seed", [1])
def test_hard_worlds_have_narrow_doors_tiles_in_passages_and_are_solvable_for_the_body_alone(seed):
    from minitask5.evaluation.worldgen import BODY_CHECK_RADIUS, STYLES

    world, data = generate_world(seed, f"hard_{seed}", STYLES["hard"])
    assert BODY_CHECK_RADIUS == pytest.approx(0.306 / 2 + 0.05)
    assert oracle_tour_length(world, OracleConfig(body_radius=BODY_CHECK_RADIUS)) is not None
    inner = [w for w in world.walls if w.size[0] < max(v.size[0] for v in world.walls) - 1.0]
    assert len(world.tiles) >= 2 and inner
    assert any(t.size != (0.5, 0.5) for t in world.tiles) or len(world.tiles) >= 3  # a corridor tile or door tiles


def test_corridor_tiles_leave_the_stated_strip_to_the_corridor_walls_face():
    from minitask5.evaluation.worldgen import STYLES, WALL_THICKNESS

    config = STYLES["hard"]
    strips = []
    for seed in range(1, 7):
        world, _ = generate_world(seed, f"hard_{seed}", config)
        north_face = config.corridor_width - WALL_THICKNESS / 2
        strips += [north_face - (t.center[1] + t.size[1] / 2) for t in world.tiles if t.size[1] > 0.5]
    assert strips, "no corridor tile in six hard worlds"
    assert all(config.door_tile_gap[0] - 1e-3 <= g <= config.door_tile_gap[1] + 1e-3 for g in strips), strips


def test_hard_worlds_are_not_all_solvable_with_the_explorers_clearance():
    """A generator that only makes worlds the explorer's own clearances solve measures nothing."""
    from minitask5.evaluation.worldgen import STYLES

    closed = (oracle_tour_length(generate_world(seed, f"hard_{seed}", STYLES["hard"])[0],
                                 OracleConfig(body_radius=0.27)) is None for seed in range(1, 6))
    assert any(closed), "every hard world passes the explorer's 0.27 m clearance: not hard"
