"""The thin ROS layer: message conversion, ``~parameters`` and node wiring around the core."""
