"""Conversions between core types and ROS messages."""
from __future__ import annotations

import numpy as np
import rospy
from geometry_msgs.msg import Pose
from nav_msgs.msg import MapMetaData, OccupancyGrid

from minitask5.maps import GridMap


def grid_to_occupancy_grid(grid: GridMap, frame_id: str, stamp: rospy.Time) -> OccupancyGrid:
    """A nav_msgs/OccupancyGrid of ``grid`` in ``frame_id``."""
    msg = OccupancyGrid()
    msg.header.frame_id = frame_id
    msg.header.stamp = stamp
    msg.info = map_metadata(grid, stamp)
    msg.data = np.ascontiguousarray(grid.data, dtype=np.int8).ravel().tolist()
    return msg


def map_metadata(grid: GridMap, stamp: rospy.Time) -> MapMetaData:
    """The nav_msgs/MapMetaData of ``grid``."""
    info = MapMetaData()
    info.map_load_time = stamp
    info.resolution = float(grid.resolution)
    info.width = grid.width
    info.height = grid.height
    origin = Pose()
    origin.position.x, origin.position.y = float(grid.origin[0]), float(grid.origin[1])
    origin.orientation.w = 1.0
    info.origin = origin
    return info


def occupancy_grid_to_grid(msg: OccupancyGrid) -> GridMap:
    """A GridMap of ``msg`` (its origin's rotation is ignored)."""
    data = np.asarray(msg.data, dtype=np.int8).reshape(msg.info.height, msg.info.width)
    origin = (msg.info.origin.position.x, msg.info.origin.position.y)
    return GridMap(data.copy(), msg.info.resolution, origin)
