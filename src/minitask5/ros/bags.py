"""Recorded laser bags: scans and odometry read with rosbag (no roscore needed), mapped by the core."""
from __future__ import annotations

from typing import List, Optional, Tuple

import numpy as np
import rosbag
from sensor_msgs.msg import LaserScan

from minitask5.mapping.agreement import Agreement, map_agreement
from minitask5.mapping.occupancy import GridConfig, OccupancyGrid
from minitask5.mapping.scan_match import MatchConfig, matched_poses
from minitask5.mapping.trajectory import PoseTrack
from minitask5.ros.tf_utils import yaw_of
from minitask5.scan import classify_scan


def read_scans_and_poses(path: str, scan_topic: str = "/scan", pose_topic: str = "/pose"
                         ) -> Tuple[List[LaserScan], PoseTrack]:
    """Every LaserScan on ``scan_topic`` and the nav_msgs/Odometry poses on ``pose_topic`` (by header stamp)."""
    scans, times, poses = [], [], []
    with rosbag.Bag(path) as bag:
        for topic, msg, _ in bag.read_messages(topics=[scan_topic, pose_topic]):
            if topic == scan_topic:
                scans.append(msg)
            else:
                pose = msg.pose.pose
                times.append(msg.header.stamp.to_sec())
                poses.append((pose.position.x, pose.position.y, yaw_of(pose.orientation)))
    return scans, PoseTrack.from_samples(times, poses)


def grid_from_scans(scans: List[LaserScan], track: PoseTrack, offset: float = 0.0, every: int = 1,
                    config: Optional[GridConfig] = None) -> Tuple[OccupancyGrid, int]:
    """An occupancy grid of the scans, each at the pose interpolated at (its stamp + ``offset`` s).

    The laser is taken to sit at the pose's frame. Returns the grid and how many scans had a pose.
    """
    grid = OccupancyGrid(config or GridConfig(initial_extent=(-2, -2, 2, 2), max_free_range=5.0))
    used = 0
    for scan in scans[::every]:
        pose = track.at(scan.header.stamp.to_sec() + offset)
        if pose is None:
            continue
        grid.update(pose, classify_scan(np.asarray(scan.ranges), scan.angle_min, scan.angle_increment,
                                        scan.range_min, scan.range_max))
        used += 1
    return grid, used


def half_agreement(scans: List[LaserScan], track: PoseTrack, offset: float = 0.0,
                   match: Optional[MatchConfig] = None, margin: float = 6.0) -> Agreement:
    """Agreement of the maps of the first and the second half of ``scans`` (0.05 m cells).

    Each scan is paired with the pose at (its stamp + ``offset`` s). With ``match``, the poses of the
    whole recording are first corrected by scan-to-map matching (one pass, as a localiser would),
    and both halves are mapped from the corrected poses; without, from odometry alone.
    """
    odometry = [track.at(scan.header.stamp.to_sec() + offset) for scan in scans]
    known = np.array([p for p in odometry if p is not None])
    extent = (known[:, 0].min() - margin, known[:, 1].min() - margin, known[:, 0].max() + margin,
              known[:, 1].max() + margin)
    config = GridConfig(initial_extent=extent, fixed_extent=True, max_free_range=5.0)
    points = [classify_scan(np.asarray(s.ranges), s.angle_min, s.angle_increment, s.range_min, s.range_max)
              for s in scans]
    poses = matched_poses(OccupancyGrid(config), odometry, points, match) if match is not None else odometry
    halves = (OccupancyGrid(config), OccupancyGrid(config))
    for i, (pose, scan) in enumerate(zip(poses, points)):
        if pose is not None:
            halves[0 if i < len(scans) // 2 else 1].update(pose, scan)
    return map_agreement(*halves)
