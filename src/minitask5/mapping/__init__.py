"""Mapping core (no rospy): the log-odds occupancy grid, frontiers, and the camera-coverage layer."""
