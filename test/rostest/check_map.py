#!/usr/bin/python3
"""rostest node: the map served by launch/map.launch is the training world's."""
import unittest

import rospy
import rostest
from nav_msgs.msg import OccupancyGrid


def value_at(msg, x, y):
    col = int((x - msg.info.origin.position.x) / msg.info.resolution)
    row = int((y - msg.info.origin.position.y) / msg.info.resolution)
    return msg.data[row * msg.info.width + col]


class MapIsServed(unittest.TestCase):
    def test_map_has_free_spawn_and_occupied_walls(self):
        msg = rospy.wait_for_message("map", OccupancyGrid, timeout=30.0)
        self.assertEqual(msg.header.frame_id, "map")
        self.assertAlmostEqual(msg.info.resolution, rospy.get_param("~resolution"), places=6)
        self.assertEqual(value_at(msg, -1.5, 4.2), 0)
        self.assertEqual(value_at(msg, 6.499, 0.197), 100)  # east wall
        self.assertEqual(len(msg.data), msg.info.width * msg.info.height)


if __name__ == "__main__":
    rospy.init_node("check_map")
    rostest.rosrun("minitask5", "check_map", MapIsServed)
