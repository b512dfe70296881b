#!/usr/bin/python3
"""rostest node: what the explorer rebuilt from a replayed bag agrees with the world it was recorded in.

The test may read the world file (ground truth); the explorer never does.
"""
import time
import unittest

import cv2
import numpy as np
import rospy
import rostest
from nav_msgs.msg import OccupancyGrid
from visualization_msgs.msg import Marker, MarkerArray

from minitask5.maps import OCCUPIED, rasterize_tiles, rasterize_world
from minitask5.world import open_world


def cell_centres(msg, mask):
    """Map coordinates (N, 2) m of the cells of ``msg`` where ``mask`` (H, W) holds."""
    rows, cols = np.nonzero(mask)
    res, origin = msg.info.resolution, msg.info.origin.position
    return np.stack([origin.x + (cols + 0.5) * res, origin.y + (rows + 0.5) * res], axis=1)


def distances_to(truth, truth_mask, points):
    """Distance (m) from each point to the nearest cell of ``truth`` where ``truth_mask`` holds."""
    far = cv2.distanceTransform((~truth_mask).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE) * truth.resolution
    cols = np.clip(((points[:, 0] - truth.origin[0]) / truth.resolution).astype(int), 0, truth.width - 1)
    rows = np.clip(((points[:, 1] - truth.origin[1]) / truth.resolution).astype(int), 0, truth.height - 1)
    return far[rows, cols]


def grid_of(msg):
    return np.asarray(msg.data, dtype=np.int8).reshape(msg.info.height, msg.info.width)


class ReplayRebuildsTheWorld(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        until = rospy.get_param("~until")
        deadline = time.monotonic() + 240.0
        while rospy.get_time() < until and time.monotonic() < deadline and not rospy.is_shutdown():
            time.sleep(0.1)
        time.sleep(1.0)  # the explorer's last cycle after the bag's end
        cls.reached = rospy.get_time()
        cls.map = rospy.wait_for_message("/explorer/map", OccupancyGrid, timeout=10.0)
        cls.keepout = rospy.wait_for_message("/explorer/keepout", OccupancyGrid, timeout=10.0)
        cls.objects = rospy.wait_for_message("/explorer/objects", MarkerArray, timeout=10.0)
        cls.world = open_world(rospy.get_param("~world"))
        cls.truth = rasterize_world(cls.world, 0.05)

    def test_the_whole_bag_was_played(self):
        self.assertGreaterEqual(self.reached, rospy.get_param("~until"))

    def test_walls_it_mapped_are_true_walls(self):
        data = grid_of(self.map)
        walls = cell_centres(self.map, data >= 65)
        self.assertGreater(len(walls), 500)
        off = distances_to(self.truth, self.truth.data == OCCUPIED, walls)
        self.assertGreater(float(np.mean(off <= 0.1)), 0.95, f"median {np.median(off):.3f} m")

    def test_floor_it_mapped_free_is_free(self):
        data = grid_of(self.map)
        floor = cell_centres(self.map, (data >= 0) & (data <= 35))
        self.assertGreater(len(floor) * self.map.info.resolution ** 2, 10.0)  # m^2 of floor, not an empty map
        inside = distances_to(self.truth, self.truth.data != OCCUPIED, floor)  # 0 where the truth is free
        self.assertGreater(float(np.mean(inside <= 0.05)), 0.98)

    def test_objects_it_found_are_true_objects_each_once(self):
        labels = [m for m in self.objects.markers if m.type == Marker.TEXT_VIEW_FACING]
        self.assertGreaterEqual(len(labels), 2, [m.text for m in labels])  # the recording found 3
        matched = set()
        for marker in labels:
            cls = marker.text.split()[0]
            near = [(np.hypot(o.center[0] - marker.pose.position.x, o.center[1] - marker.pose.position.y), i)
                    for i, o in enumerate(self.world.objects) if o.kind == cls]
            distance, index = min(near)
            self.assertLess(distance, 0.5, marker.text)
            self.assertNotIn(index, matched, f"{marker.text} repeats an object")
            matched.add(index)

    def test_tiles_it_mapped_lie_on_true_tiles(self):
        tiles = cell_centres(self.keepout, grid_of(self.keepout) == 100)
        self.assertGreater(len(tiles), 50)
        truth = rasterize_tiles(self.world, 0.05)
        off = distances_to(truth, truth.data == 100, tiles)
        self.assertGreater(float(np.mean(off <= 0.15)), 0.9, f"median {np.median(off):.3f} m")


if __name__ == "__main__":
    rospy.init_node("check_replay")
    rostest.rosrun("minitask5", "check_replay", ReplayRebuildsTheWorld)
