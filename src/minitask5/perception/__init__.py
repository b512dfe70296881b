"""Perception core (no rospy): colour blobs, object localisation and memory, blue-tile projection."""
