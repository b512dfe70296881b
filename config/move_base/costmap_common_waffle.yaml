# Costmap settings shared by the global and local costmaps of a TurtleBot3 Waffle (Pi).
# Footprint in base_footprint (m): the 0.281 m x 0.306 m body, its centre 0.064 m behind base_footprint.
footprint: [[-0.205, -0.153], [-0.205, 0.153], [0.077, 0.153], [0.077, -0.153]]
footprint_padding: 0.01
obstacle_layer:
  observation_sources: scan
  scan: {sensor_frame: base_scan, data_type: LaserScan, topic: scan, marking: true, clearing: true,
         obstacle_range: 3.0, raytrace_range: 3.5, inf_is_valid: true}
# Blue tiles from the explorer, as an obstacle-layer source of its own: marking only, and in a layer
# no laser clears (the laser passes over tiles and would clear them). The cloud is in the map frame,
# so obstacle_range is measured from the map origin: keep it larger than the world.
tile_layer:
  # an obstacle layer clears the cells under the footprint by default: a body already touching a tile
  # (or a map -> odom correction moving the tiles under it) would see the tile vanish there and drive on
  footprint_clearing_enabled: false
  observation_sources: tiles
  tiles: {sensor_frame: map, data_type: PointCloud2, topic: /explorer/keepout_cloud, marking: true, clearing: false,
          min_obstacle_height: 0.0, max_obstacle_height: 0.5, obstacle_range: 100.0, expected_update_rate: 0.0}
# Tiles are lethal for the body, and the robot also keeps off their edge by keepout_radius in the
# explorer (0.27 m): inflation makes cells nearer than the circumscribed radius expensive.
inflation_layer:
  inflation_radius: 0.5
  cost_scaling_factor: 5.0
