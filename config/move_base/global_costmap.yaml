# The global costmap: the map (from a map server, or the explorer's own ~map when there is none),
# the explorer's ~keepout grid as a second static layer (tiles = 100 = lethal, combined by maximum),
# the laser, and inflation.
global_costmap:
  global_frame: map
  robot_base_frame: base_footprint
  update_frequency: 5.0
  publish_frequency: 1.0
  transform_tolerance: 0.5
  rolling_window: false
  track_unknown_space: true
  plugins:
    - {name: static_layer, type: "costmap_2d::StaticLayer"}
    - {name: keepout_layer, type: "costmap_2d::StaticLayer"}
    - {name: obstacle_layer, type: "costmap_2d::ObstacleLayer"}
    - {name: inflation_layer, type: "costmap_2d::InflationLayer"}
  static_layer:
    map_topic: /map
    subscribe_to_updates: true
  keepout_layer:
    map_topic: /explorer/keepout
    subscribe_to_updates: true
    use_maximum: true  # add tiles to what lies below instead of overwriting it
    trinary_costmap: false
    track_unknown_space: false
    lethal_cost_threshold: 100
