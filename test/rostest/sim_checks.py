#!/usr/bin/python3
"""rostest node for sim.launch: tf tree, camera image, and driving into a wall stops at it."""
import json
import math
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo, Image, LaserScan
from std_msgs.msg import String

WALL_FACE_X = -1.032 - 0.075  # west face of the wall east of the spawn (training world)
FRONT_OF_BASE = -0.064 + 0.281 / 2  # waffle body front, m ahead of base_footprint


class SimLaunch(unittest.TestCase):
    def test_1_tf_resolves_map_to_camera_optical_frame(self):
        buffer = tf2_ros.Buffer()
        tf2_ros.TransformListener(buffer)
        tf = buffer.lookup_transform("map", "camera_rgb_optical_frame", rospy.Time(0), rospy.Duration(20.0))
        # camera 0.069 m ahead and 0.047 m right of the spawn (-1.5, 4.2) facing +x, 0.117 m up
        self.assertAlmostEqual(tf.transform.translation.x, -1.5 + 0.069, delta=0.01)
        self.assertAlmostEqual(tf.transform.translation.y, 4.2 - 0.047, delta=0.01)
        self.assertAlmostEqual(tf.transform.translation.z, 0.117, delta=0.005)
        buffer.lookup_transform("base_footprint", "base_scan", rospy.Time(0), rospy.Duration(5.0))

    def test_2_sensors_have_turtlebot3_types_and_frames(self):
        scan = rospy.wait_for_message("scan", LaserScan, timeout=20.0)
        self.assertEqual(scan.header.frame_id, "base_scan")
        self.assertEqual(len(scan.ranges), 360)
        self.assertAlmostEqual(scan.range_max, 3.5)
        image = rospy.wait_for_message("camera/rgb/image_raw", Image, timeout=20.0)
        self.assertEqual((image.encoding, image.width, image.height), ("rgb8", 640, 480))
        self.assertEqual(image.header.frame_id, "camera_rgb_optical_frame")
        info = rospy.wait_for_message("camera/rgb/camera_info", CameraInfo, timeout=20.0)
        self.assertAlmostEqual(info.K[0], 320 / math.tan(1.085 / 2), places=3)
        odom = rospy.wait_for_message("odom", Odometry, timeout=20.0)
        self.assertEqual((odom.header.frame_id, odom.child_frame_id), ("odom", "base_footprint"))

    def test_3_driving_into_a_wall_stops_at_it_and_counts_one_collision(self):
        pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        forward = Twist()
        forward.linear.x = 0.2
        end = rospy.Time.now() + rospy.Duration(6.0)
        rate = rospy.Rate(10)
        while rospy.Time.now() < end and not rospy.is_shutdown():
            pub.publish(forward)
            rate.sleep()
        pub.publish(Twist())
        truth = rospy.wait_for_message("sim/ground_truth", Odometry, timeout=10.0)
        front = truth.pose.pose.position.x + FRONT_OF_BASE
        self.assertLessEqual(front, WALL_FACE_X + 1e-3)
        self.assertGreater(front, WALL_FACE_X - 0.01)
        rospy.sleep(1.5)  # sim/stats is published once a sim second
        stats = json.loads(rospy.wait_for_message("sim/stats", String, timeout=10.0).data)
        self.assertEqual(stats["collisions"], 1, stats)
        self.assertEqual(stats["contacts"][0]["what"], "wall 19")
        self.assertEqual(stats["tile_entries"], 0)


if __name__ == "__main__":
    rospy.init_node("sim_checks")
    rostest.rosrun("minitask5", "sim_checks", SimLaunch)
