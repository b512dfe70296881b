# Explorer parameters for the real move_base (navfn + DWA with config/move_base/, waffle), loaded on top of
# config/explorer.yaml (roslaunch minitask5 explorer.launch planner_params:=$(find minitask5)/config/explorer_move_base.yaml;
# mission_move_base.launch does). move_base plans where the centre keeps the inscribed radius (0.163 m, the
# default robot_radius, which this package's navigator can crawl) off obstacles, but DWA cannot follow such
# a plan: on the training world goals between a box and the south wall aborted ("a valid control could not
# be found") for 400 s, again and again, and one of the drives out brushed the box (session 15). 0.18 m keeps the
# explorer's goals and paths where DWA drives; straight passages of 0.5 m stay open.
# Clearance the planner keeps from obstacles (keep equal to the costmap's inscribed radius or more). [m]
robot_radius: 0.18
