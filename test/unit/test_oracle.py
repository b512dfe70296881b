"""The oracle's lower bound on time-to-all-objects, on hand-made worlds."""
import math

import pytest

from minitask5.evaluation.oracle import OracleConfig, _shortest_tour, oracle_time, oracle_tour_length
from minitask5.world import open_world, parse_world

ROOM_WALLS = [{"center": [0, 3.05], "size": [8.2, 0.1]}, {"center": [0, -3.05], "size": [8.2, 0.1]},
              {"center": [4.05, 0], "size": [6.2, 0.1], "yaw": math.pi / 2},
              {"center": [-4.05, 0], "size": [6.2, 0.1], "yaw": math.pi / 2}]


def room(objects, walls=()):
    return parse_world({"name": "oracle_room", "robot": {"pose": [-3.0, 0.0, 0.0]},
                        "walls": ROOM_WALLS + list(walls), "objects": objects})


def hydrant(x, y, name="h"):
    return {"id": name, "kind": "red", "shape": "cylinder", "center": [x, y], "radius": 0.15, "height": 0.7}


def test_one_object_in_an_open_room_is_the_straight_line_to_its_stop_ring():
    length = oracle_tour_length(room([hydrant(1.0, 0.0)]))
    straight = 4.0 - 0.15 - 0.5  # spawn to the hydrant's surface, less the stop distance
    assert straight - 0.15 <= length <= straight + 0.1
    assert oracle_time(room([hydrant(1.0, 0.0)])) == pytest.approx(length / 0.26)


def test_the_tour_visits_the_nearer_object_first():
    near, far = hydrant(-1.0, 0.0, "near"), hydrant(3.0, 0.0, "far")
    length = oracle_tour_length(room([far, near]))
    alone = oracle_tour_length(room([far]))
    assert alone < length < alone + 0.5  # the near one is on the way: stopping there costs a small detour


def test_a_walled_in_object_has_no_bound_and_a_wall_makes_the_way_longer():
    box = [{"center": [1.0, 0.5], "size": [1.0, 0.1]}, {"center": [1.0, -0.5], "size": [1.0, 0.1]},
           {"center": [1.5, 0.0], "size": [1.0, 0.1], "yaw": math.pi / 2},
           {"center": [0.5, 0.0], "size": [1.0, 0.1], "yaw": math.pi / 2}]
    assert oracle_tour_length(room([hydrant(1.0, 0.0)], walls=box)) is None
    screen = [{"center": [-1.0, 0.0], "size": [4.0, 0.1], "yaw": math.pi / 2}]  # a wall across the way, gaps at ends
    assert oracle_tour_length(room([hydrant(1.0, 0.0)], walls=screen)) > oracle_tour_length(room([hydrant(1.0, 0.0)]))


def test_line_of_sight_is_required():
    # the hydrant in a niche open to the north only: the stop cells south of it cannot see it
    niche = [{"center": [1.0, -0.35], "size": [1.0, 0.1]}, {"center": [0.55, 0.0], "size": [0.8, 0.1], "yaw": 1.5708},
             {"center": [1.45, 0.0], "size": [0.8, 0.1], "yaw": 1.5708}]
    open_way = oracle_tour_length(room([hydrant(1.0, 0.0)]))
    assert oracle_tour_length(room([hydrant(1.0, 0.0)], walls=niche)) > open_way + 0.3


def test_shortest_open_tour_chooses_order_and_poses_together():
    import numpy as np

    one = np.array
    assert _shortest_tour([one([1.0]), one([5.0])], [[one([[0.0]]), one([[1.0]])], [one([[1.0]]), one([[0.0]])]]) == 2.0
    # node 0 has two poses: the nearer one (1 m) is 9 m from node 1, the farther (2 m) only 1 m
    first = [one([1.0, 2.0]), one([10.0])]
    legs = [[None, one([[9.0], [1.0]])], [one([[9.0, 1.0]]), None]]
    assert _shortest_tour(first, legs) == 3.0
    assert _shortest_tour([one([np.inf])], [[None]]) is None


def test_training_world_bound():
    seconds = oracle_time(open_world("comp4034_training"), OracleConfig())
    assert 30.0 < seconds < 90.0  # the four objects lie 10-20 m of driving apart
