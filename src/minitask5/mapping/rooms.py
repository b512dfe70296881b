"""Rooms on an occupancy grid: the floor cut at passages narrower than a door.

A cell is *wide* where the nearest occupied cell is at least ``door_clearance`` m away, so a passage
narrower than about twice that (a door, a corridor) holds no wide cell and cuts the wide cells apart.
Connected wide cells of at least ``min_area`` m^2 are a room; every other cell belongs to the room of
the nearest wide cell within ``reach`` m, or to none (label 0). Unknown cells count as open: until the
laser has mapped the walls, all is one room. The explorer's target choice uses it to finish the room
it is in before it crosses a door (explorer/targets.py).
"""
from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np


@dataclass(frozen=True)
class RoomConfig:
    door_clearance: float = 0.55  # m: cells at least this far from any occupied cell are inside a room
    min_area: float = 1.0  # m^2: smaller pieces of wide cells (between boxes) are no room of their own
    reach: float = 1.0  # m: a cell this near a room's wide cells is in that room


def room_labels(occupied: np.ndarray, resolution: float, config: RoomConfig = RoomConfig()) -> np.ndarray:
    """Room label (int32 grid; 0: in no room) of each cell of a grid whose ``occupied`` cells (bool) are walls
    and obstacles; ``resolution`` in m per cell."""
    if not occupied.any():
        return np.ones(occupied.shape, dtype=np.int32)
    clearance = cv2.distanceTransform((~occupied).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    wide = clearance * resolution - resolution / 2.0 >= config.door_clearance
    count, labels, stats, _ = cv2.connectedComponentsWithStats(wide.astype(np.uint8), connectivity=8)
    small = stats[:, cv2.CC_STAT_AREA] * resolution ** 2 < config.min_area
    small[0] = True
    wide &= ~small[labels]
    if not wide.any():
        return np.zeros(occupied.shape, dtype=np.int32)
    # each cell's nearest wide cell (as a pixel index), then that cell's room
    distance, nearest = cv2.distanceTransformWithLabels((~wide).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_5,
                                                        labelType=cv2.DIST_LABEL_PIXEL)  # no PRECISE here
    room_of_index = np.zeros(int(nearest.max()) + 1, dtype=np.int32)
    room_of_index[nearest[wide]] = labels[wide]
    rooms = room_of_index[nearest]
    rooms[distance * resolution > config.reach] = 0
    return rooms
