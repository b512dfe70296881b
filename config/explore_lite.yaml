# explore_lite's strategy (http://wiki.ros.org/explore_lite) as far as the explorer reproduces it, for
# comparison: laser frontiers only (no camera-coverage targets), scored potential_scale x distance
# minus gain_scale x size, frontiers under its default min_frontier_size ignored, the goal
# re-chosen at its planner_frequency (0.33 Hz), and a goal given up after its progress_timeout (30 s).
# Load on top of config/explorer.yaml (mission.launch explorer_overrides:=..., or
# rosrun minitask5 evaluate --policy explore_lite). Objects are still approached when seen.
frontier_scoring: explore_lite
min_frontier_size: 0.75        # m
min_unseen_area: 1000.0        # m^2: no area is ever large enough, so only laser frontiers are targets
sweep_min_area: 0.0            # nor the slivers at the end
goal_reselect_period: 3.0      # s
goal_stall_time: 30.0          # s
goal_max_interruptions: 1000000  # explore_lite gives up on progress timeouts only
min_unknown_pocket: 0.0        # every frontier counts, however small the unknown behind it
start_spin_speed: 0.0          # explore_lite sends its first goal at once, no look round
