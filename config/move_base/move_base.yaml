# move_base itself: navfn for global plans, DWA for local control (both in the navigation stack).
base_global_planner: navfn/NavfnROS
base_local_planner: dwa_local_planner/DWAPlannerROS
controller_frequency: 10.0
planner_frequency: 1.0  # re-plan as the explorer's map grows
planner_patience: 5.0
controller_patience: 10.0
oscillation_timeout: 15.0
oscillation_distance: 0.2
conservative_reset_dist: 3.0
recovery_behavior_enabled: true
clearing_rotation_allowed: true  # rotate_recovery: the tile layer's cells stay, only the laser is cleared
shutdown_costmaps: false
NavfnROS:
  allow_unknown: true  # frontier goals lie next to unknown space
  default_tolerance: 0.1
