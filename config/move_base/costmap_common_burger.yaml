# Costmap settings shared by the global and local costmaps of a TurtleBot3 Burger.
# The burger is round enough for a radius (m) around base_footprint.
robot_radius: 0.105
footprint_padding: 0.01
obstacle_layer:
  observation_sources: scan
  scan: {sensor_frame: base_scan, data_type: LaserScan, topic: scan, marking: true, clearing: true,
         obstacle_range: 3.0, raytrace_range: 3.5, inf_is_valid: true}
# Blue tiles from the explorer, marking only, in a layer no laser clears (see costmap_common_waffle.yaml).
tile_layer:
  # an obstacle layer clears the cells under the footprint by default: a body already touching a tile
  # (or a map -> odom correction moving the tiles under it) would see the tile vanish there and drive on
  footprint_clearing_enabled: false
  observation_sources: tiles
  tiles: {sensor_frame: map, data_type: PointCloud2, topic: /explorer/keepout_cloud, marking: true, clearing: false,
          min_obstacle_height: 0.0, max_obstacle_height: 0.5, obstacle_range: 100.0, expected_update_rate: 0.0}
inflation_layer:
  inflation_radius: 0.4
  cost_scaling_factor: 5.0
