# Tuned by `rosrun minitask5 tune` on 2026-12-18 (docs/benchmarks.md, session 18): the best of 25 trials over 8
# generated worlds (200 missions); on 6 held-out worlds it found every object in 64.5 s on average against the
# default's 77.2 s. Not the default (session 21: with gain_weight 2.7 the ROS training mission ping-ponged between two slivers to the time limit). Load it on top of
# config/explorer.yaml: evaluate --policy config/tuned.yaml, or mission.launch explorer_overrides:=<this file>.
gain_weight: 2.6988
min_unseen_area: 0.2904
unseen_join: 1.9755
