"""Node ``map_publisher``: serves a map on ``map`` (latched), where map_server is not installed.

Parameters (private):
  ~map (str, ""): a map_server YAML file to serve, as ``rosrun map_server map_server FILE``.
  ~world (str, ""): instead of ~map, a world (bare name or path) rasterised as a laser SLAM would map it.
  ~resolution (float, 0.05 m/cell): cell size when rasterising ~world.
  ~layer (str, "obstacles"): with ~world, "obstacles" for what the laser sees, or "tiles" for a keepout
      grid of the world's blue tiles (100 = tile; ground truth, for testing a navigator).
  ~frame_id (str, "map"): frame of the published grid.
Publishes ``map`` (nav_msgs/OccupancyGrid) and ``map_metadata`` (nav_msgs/MapMetaData), both latched.
"""
from __future__ import annotations

import sys
from typing import Tuple

import rospy
from nav_msgs.msg import MapMetaData, OccupancyGrid

from minitask5.maps import GridMap, MapFileError, load_map, rasterize_tiles, rasterize_world
from minitask5.ros.conversions import grid_to_occupancy_grid
from minitask5.world import WorldError, open_world


def _load_grid() -> Tuple[GridMap, str]:
    map_file = str(rospy.get_param("~map", ""))
    world_name = str(rospy.get_param("~world", ""))
    if bool(map_file) == bool(world_name):
        raise ValueError("set exactly one of ~map (a map_server YAML) and ~world (a world name or path)")
    if map_file:
        return load_map(map_file), map_file
    resolution = float(rospy.get_param("~resolution", 0.05))
    if resolution <= 0:
        raise ValueError(f"~resolution must be positive, got {resolution}")
    layer = str(rospy.get_param("~layer", "obstacles"))
    if layer not in ("obstacles", "tiles"):
        raise ValueError(f"~layer must be obstacles or tiles, got {layer!r}")
    world = open_world(world_name)
    rasterize = rasterize_world if layer == "obstacles" else rasterize_tiles
    return rasterize(world, resolution), f"the {layer} of world {world.name} ({world.source})"


def main(initialised: bool = False) -> None:
    if not initialised:
        rospy.init_node("map_publisher")
    try:
        grid, origin_text = _load_grid()
    except (ValueError, MapFileError, WorldError) as err:
        rospy.logfatal(f"map_publisher: {err}")
        sys.exit(1)
    frame_id = str(rospy.get_param("~frame_id", "map"))
    msg = grid_to_occupancy_grid(grid, frame_id, rospy.Time.now())
    map_pub = rospy.Publisher("map", OccupancyGrid, queue_size=1, latch=True)
    meta_pub = rospy.Publisher("map_metadata", MapMetaData, queue_size=1, latch=True)
    map_pub.publish(msg)
    meta_pub.publish(msg.info)
    rospy.loginfo(f"map_publisher: serving {grid.width}x{grid.height} cells at {grid.resolution} m "
                  f"from {origin_text} on {map_pub.resolved_name}")
    rospy.spin()
