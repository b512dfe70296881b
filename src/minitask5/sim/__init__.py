"""The embedded headless simulator's core: a TurtleBot3 waffle in a world file, no rospy.

``scene`` turns a World into arrays, ``raycast`` intersects rays with them, ``laser`` and
``camera`` model the sensors, ``collision`` tests the footprint, ``drive`` integrates the
differential drive, and ``simulator`` ties them together with statistics.
"""
