"""mapping/rooms.py: the floor cut into rooms at passages narrower than a door."""
import numpy as np

from minitask5.mapping.rooms import RoomConfig, room_labels

RES = 0.05  # m per cell


def two_rooms(door_m: float) -> np.ndarray:
    """A 5 m x 3 m arena (walls one cell thick) split at x = 2.5 m by a wall with a door ``door_m`` wide."""
    occupied = np.zeros((60, 100), dtype=bool)
    occupied[0, :] = occupied[-1, :] = occupied[:, 0] = occupied[:, -1] = True
    occupied[:, 50] = True
    half = int(round(door_m / RES / 2))
    occupied[30 - half:30 + half, 50] = False
    return occupied


def test_a_door_narrower_than_twice_the_clearance_splits_the_floor_and_its_cells_join_a_room():
    rooms = room_labels(two_rooms(1.0), RES)
    west, east, door = rooms[30, 20], rooms[30, 80], rooms[30, 50]
    assert west != 0 and east != 0 and west != east
    assert door in (west, east)  # within reach of the wide cells on both sides: one of them
    assert (rooms[5:55, 5:45] == west).all() and (rooms[5:55, 55:95] == east).all()


def test_a_wide_opening_is_one_room_and_an_empty_grid_is_one_room():
    rooms = room_labels(two_rooms(1.6), RES)
    assert rooms[30, 20] == rooms[30, 80] != 0
    assert (room_labels(np.zeros((10, 10), dtype=bool), RES) == 1).all()


def test_a_nook_too_small_for_a_room_is_in_none_beyond_reach():
    occupied = two_rooms(1.0)
    config = RoomConfig(min_area=20.0, reach=0.5)  # neither side (7.2 m^2 each) is a room now
    assert (room_labels(occupied, RES, config) == 0).all()
