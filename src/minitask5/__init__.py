"""minitask5: autonomous frontier search for red and green objects with a TurtleBot3.

The modules directly in this package and its sub-packages other than ``ros`` are the
pure core: numpy, OpenCV and dataclasses, no rospy. ``minitask5.ros`` is the thin ROS layer.
"""
__version__ = "0.1.0"
