"""The navigator's core (no rospy): costmap layers, grid planner, path follower, safety check, goal logic."""
