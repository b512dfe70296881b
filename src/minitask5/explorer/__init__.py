"""The explorer's core (no rospy): the world model it builds, its behaviours and the subsumption arbiter."""
