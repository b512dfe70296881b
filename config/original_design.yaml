# The coursework design (../shared/original-design.md) as far as the explorer reproduces it, for
# comparison: load it on top of config/explorer.yaml, e.g.
#   roslaunch minitask5 mission.launch explorer_overrides:=$(rospack find minitask5)/config/original_design.yaml
# `rosrun minitask5 evaluate --policy original` also gives the navigator the world's prebuilt map,
# as the original design gave move_base one (with AMCL). Not reproduced: its tile test by image row
# (here blue pixels are projected onto the floor, and tiles go into move_base's costmap, the fix its
# discussion asked for), its object position from the front beam (here the blob's bearing picks the beam).
resolution: 0.5                 # m: a 0.5 m grid
map_beams: 16                   # from 16 beams, 22.5 degrees apart
map_update_period: 1.0          # s: once a second (move_base blocked the node in between)
one_blob_per_colour: true       # one centroid per colour mask from image moments
min_blob_area: 0.0              # no minimum blob size
frontier_scoring: nearest       # the nearest frontier in a straight line
goal_hold_time: 1.0             # s: move_base runs for 1 s, then the goal is cancelled and chosen again
spin_every_distance: 5.0        # m: a full turn on the spot after every 5 m
start_spin_speed: 0.0           # no look round at the start: its spins came every 5 m of driving
known_object_rule: cardinal     # an object in the same cardinal direction as a found one is that one
min_sightings: 1                # announced on first sight
approach_found_objects: true    # drives on to stop at 0.5 m in front of each object
reachable_targets_only: false   # the nearest frontier goes to move_base, reachable or not (it plans on a prebuilt map)
goal_max_interruptions: 1000000 # it never gave a goal up for being interrupted
min_unknown_pocket: 0.0         # every frontier counts, however small the unknown behind it
obstacle_on_turns: true         # anything within obstacle_distance ahead turns it away, turning on the spot or not
gain_weight: 0.5                # its camera-coverage targets (ours, not the coursework's) as measured in session 4
