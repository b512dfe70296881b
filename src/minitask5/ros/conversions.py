"""Conversions between core types and ROS messages."""
from __future__ import annotations

import math
from typing import List, Optional, Tuple

import numpy as np
import rospy
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import PointCloud2, PointField

from minitask5.common.gridgeom import GridGeometry
from minitask5.maps import GridMap, grid_layout_problem
from minitask5.scan import ScanPoints, blind_scan, classify_scan, scan_problem, zero_means_no_return


def private_names() -> List[str]:
    """Names set in this node's private namespace (top level), for checking them against its parameters."""
    values = rospy.get_param("~", {})
    return list(values) if isinstance(values, dict) else []


def grid_to_occupancy_grid(grid: GridMap, frame_id: str, stamp: rospy.Time) -> OccupancyGrid:
    """A nav_msgs/OccupancyGrid of ``grid`` in ``frame_id``."""
    geometry = GridGeometry(grid.resolution, grid.origin[0], grid.origin[1], grid.width, grid.height)
    return occupancy_msg(grid.data, geometry, frame_id, stamp)


def occupancy_grid_problem(msg: OccupancyGrid) -> Optional[str]:
    """What makes a nav_msgs/OccupancyGrid unusable (naming the field), or None."""
    info = msg.info
    q = info.origin.orientation
    yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
    return grid_layout_problem(info.width, info.height, len(msg.data), info.resolution, info.origin.position.x,
                               info.origin.position.y, yaw)


def pose_problem(pose) -> Optional[str]:
    """What makes a geometry_msgs/Pose unusable as a planar goal (naming the field), or None."""
    p, q = pose.position, pose.orientation
    if not all(math.isfinite(v) for v in (p.x, p.y, p.z)):
        return f"field pose.position is not finite ({p.x}, {p.y}, {p.z})"
    values = (q.x, q.y, q.z, q.w)
    if not all(math.isfinite(v) for v in values):
        return f"field pose.orientation is not finite {values}"
    if math.sqrt(sum(v * v for v in values)) < 1e-3:
        return "field pose.orientation is a zero quaternion (no heading)"
    return None


def occupancy_grid_to_grid(msg: OccupancyGrid) -> GridMap:
    """A GridMap of ``msg`` (its origin's rotation is ignored)."""
    data = np.asarray(msg.data, dtype=np.int8).reshape(msg.info.height, msg.info.width)
    origin = (msg.info.origin.position.x, msg.info.origin.position.y)
    return GridMap(data.copy(), msg.info.resolution, origin)


def occupancy_msg(data: np.ndarray, geometry: GridGeometry, frame_id: str, stamp: rospy.Time) -> OccupancyGrid:
    """A nav_msgs/OccupancyGrid of int8 ``data`` laid on ``geometry``."""
    msg = OccupancyGrid()
    msg.header.frame_id = frame_id
    msg.header.stamp = stamp
    msg.info.map_load_time = stamp
    msg.info.resolution = float(geometry.resolution)
    msg.info.width, msg.info.height = geometry.width, geometry.height
    msg.info.origin.position.x, msg.info.origin.position.y = float(geometry.origin_x), float(geometry.origin_y)
    msg.info.origin.orientation.w = 1.0
    msg.data = np.ascontiguousarray(data, dtype=np.int8).ravel().tolist()
    return msg


def cloud_xyz(points: np.ndarray, z: float, frame_id: str, stamp: rospy.Time) -> PointCloud2:
    """An unorganised sensor_msgs/PointCloud2 (float32 x, y, z) of ``points`` (N, 2) m at height ``z`` m."""
    xyz = np.empty((len(points), 3), dtype=np.float32)
    xyz[:, :2] = np.asarray(points, dtype=np.float32).reshape(-1, 2)
    xyz[:, 2] = z
    msg = PointCloud2()
    msg.header.frame_id, msg.header.stamp = frame_id, stamp
    msg.height, msg.width = 1, len(xyz)
    msg.fields = [PointField(name, 4 * i, PointField.FLOAT32, 1) for i, name in enumerate("xyz")]
    msg.is_bigendian, msg.point_step, msg.row_step = False, 12, 12 * len(xyz)
    msg.is_dense = True
    msg.data = xyz.tobytes()
    return msg


def classify_laser_scan(msg, no_return_zero: str = "auto") -> Tuple[Optional[ScanPoints], Optional[str]]:
    """A sensor_msgs/LaserScan's classified beams, or None and what makes it unusable (naming its
    fields, or saying that it shows nothing). ``no_return_zero`` (auto, true, false): whether 0.0
    readings mean no return (see :func:`minitask5.scan.zero_means_no_return`)."""
    problem = scan_problem(len(msg.ranges), msg.angle_min, msg.angle_max, msg.angle_increment, msg.range_min,
                           msg.range_max)
    if problem is not None:
        return None, problem
    points = classify_scan(msg.ranges, msg.angle_min, msg.angle_increment, msg.range_min, msg.range_max,
                           zero_no_return=zero_means_no_return(msg.ranges, no_return_zero))
    problem = blind_scan(points, len(msg.ranges))
    return (None, problem) if problem is not None else (points, None)


def store_latest(owner, lock, name: str):
    """A subscriber callback that only stores its message as ``owner.<name>`` under ``lock``."""
    def store(msg) -> None:
        with lock:
            setattr(owner, name, msg)
    return store
