"""Mission evaluation (no rospy): scoring a mission's report against the world's ground truth."""
