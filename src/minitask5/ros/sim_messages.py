"""The simulator node's messages, as Gazebo and turtlebot3_gazebo publish them: odometry, scans, raw and
compressed images, CameraInfo, tf (the waffle's static frames). Poses in m and rad; stamps in sim time."""
from __future__ import annotations

import math
from typing import List, Tuple

import numpy as np
import rospy
from geometry_msgs.msg import Quaternion, TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo, CompressedImage, Image, LaserScan

from minitask5.robot import WAFFLE
from minitask5.sim.camera import CameraConfig, encode_jpeg
from minitask5.sim.laser import LaserConfig


def yaw_quaternion(yaw: float) -> Quaternion:
    return Quaternion(0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def transform(parent: str, child: str, xyz: Tuple[float, float, float], quat: Quaternion,
              stamp: rospy.Time) -> TransformStamped:
    msg = TransformStamped()
    msg.header.stamp = stamp
    msg.header.frame_id = parent
    msg.child_frame_id = child
    msg.transform.translation.x, msg.transform.translation.y, msg.transform.translation.z = xyz
    msg.transform.rotation = quat
    return msg


def static_transforms() -> List[TransformStamped]:
    """The waffle's fixed frames, as robot_state_publisher gives them for turtlebot3_description."""
    zero = rospy.Time(0)
    identity = Quaternion(0.0, 0.0, 0.0, 1.0)
    optical = Quaternion(-0.5, 0.5, -0.5, 0.5)  # rpy (-pi/2, 0, -pi/2): z forward, x right, y down
    camera_link = (0.064, -0.065, 0.094)
    rgb_in_link = tuple(WAFFLE.camera_xyz[i] - camera_link[i] for i in range(3))
    return [
        transform("base_footprint", "base_link", (0.0, 0.0, WAFFLE.base_link_z), identity, zero),
        transform("base_link", "base_scan", WAFFLE.scan_xyz, identity, zero),
        transform("base_link", "camera_link", camera_link, identity, zero),
        transform("camera_link", "camera_rgb_frame", rgb_in_link, identity, zero),
        transform("camera_rgb_frame", "camera_rgb_optical_frame", (0.0, 0.0, 0.0), optical, zero),
    ]


def odometry(frame: str, child: str, pose: Tuple[float, float, float], twist: Tuple[float, float],
             stamp: rospy.Time, covariance: float = 0.0) -> Odometry:
    """An Odometry of ``child`` in ``frame``: pose (x, y, yaw), twist (v m/s, w rad/s), a diagonal covariance."""
    msg = Odometry()
    msg.header.stamp = stamp
    msg.header.frame_id = frame
    msg.child_frame_id = child
    msg.pose.pose.position.x, msg.pose.pose.position.y = pose[0], pose[1]
    msg.pose.pose.orientation = yaw_quaternion(pose[2])
    msg.twist.twist.linear.x, msg.twist.twist.angular.z = twist
    if covariance > 0.0:
        msg.pose.covariance[0] = msg.pose.covariance[7] = covariance
        msg.pose.covariance[35] = covariance
        msg.twist.covariance[0] = msg.twist.covariance[35] = covariance
    return msg


def laser_scan(cfg: LaserConfig, ranges: np.ndarray, rate: float, stamp: rospy.Time) -> LaserScan:
    """A LaserScan from ``base_scan`` with the laser's layout, taken at ``rate`` Hz."""
    msg = LaserScan()
    msg.header.stamp = stamp
    msg.header.frame_id = "base_scan"
    msg.angle_min, msg.angle_max, msg.angle_increment = cfg.angle_min, cfg.angle_max, cfg.angle_increment
    msg.time_increment = 0.0
    msg.scan_time = 1.0 / rate
    msg.range_min, msg.range_max = cfg.range_min, cfg.range_max
    msg.ranges = ranges.tolist()
    return msg


def raw_image(pixels: np.ndarray) -> Image:
    """An rgb8 Image of (H, W, 3) uint8 ``pixels``."""
    msg = Image()
    msg.height, msg.width = pixels.shape[0], pixels.shape[1]
    msg.encoding = "rgb8"
    msg.is_bigendian = 0
    msg.step = msg.width * 3
    msg.data = pixels.tobytes()
    return msg


def compressed_image(pixels: np.ndarray, quality: int) -> CompressedImage:
    """A JPEG as image_transport's compressed publisher makes it (raspicam_node's format says "jpeg")."""
    return CompressedImage(format="rgb8; jpeg compressed bgr8", data=encode_jpeg(pixels, quality))


def camera_info(cfg: CameraConfig) -> CameraInfo:
    """The camera's CameraInfo (a pinhole without distortion, in ``camera_rgb_optical_frame``)."""
    info = CameraInfo()
    info.header.frame_id = "camera_rgb_optical_frame"
    info.width, info.height = cfg.width, cfg.height
    info.distortion_model = "plumb_bob"
    info.D = [0.0] * 5
    info.K = [cfg.fx, 0.0, cfg.cx, 0.0, cfg.fx, cfg.cy, 0.0, 0.0, 1.0]
    info.R = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    info.P = [cfg.fx, 0.0, cfg.cx, 0.0, 0.0, cfg.fx, cfg.cy, 0.0, 0.0, 0.0, 1.0, 0.0]
    return info
