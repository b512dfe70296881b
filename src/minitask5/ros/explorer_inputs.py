"""What the explorer node takes in, turned into the pieces of a mission cycle's input: the robot's pose, the
newest scan placed at its stamp, the newest image as pixels with its camera model and pose, a prebuilt map.
Used by :mod:`minitask5.ros.explorer_node`; poses in the explorer's frame (:class:`MapFrame`), m and rad."""
from __future__ import annotations

from typing import Any, Dict, Optional

import rospy
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import CameraInfo, CompressedImage, LaserScan

from minitask5.explorer.mission import ImageInput, Mission, PlacedScan
from minitask5.common.geometry import Pose
from minitask5.perception.camera_model import CameraPose, Intrinsics
from minitask5.ros.conversions import occupancy_grid_problem, occupancy_grid_to_grid
from minitask5.ros.images import compressed_to_rgb, raw_to_rgb
from minitask5.ros.localisation import MapFrame
from minitask5.scan import ScanPoints


class CycleInputs:
    """Messages and transforms into the mission's inputs, each problem named (throttled) on the log. ``p``: the
    node's parameters; ``camera_topic``: the image topic subscribed (raw or ``/compressed``)."""

    def __init__(self, mission: Mission, map_frame: MapFrame, p: Dict[str, Any], camera_topic: str):
        self.mission = mission
        self.map_frame = map_frame
        self.p = p
        self.camera_topic = camera_topic
        self._scan_used = None  # stamp of the latest scan the mission took

    def pose(self) -> Optional[Pose]:
        """The robot's pose in the explorer's frame, or None (saying why, throttled) while there is none."""
        if not self.map_frame.ready(rospy.get_time()):
            return None
        pose, why = self.map_frame.pose(self.p["robot_base_frame"])
        if pose is None:
            rospy.logwarn_throttle(5.0, f"explorer: no pose: {why}")
        return pose

    def place(self, scan: LaserScan, classified: ScanPoints) -> Optional[PlacedScan]:
        """A scan not given to the mission yet, placed at its stamp; None if given already or not placeable yet.
        One whose transform has not come yet is tried again next cycle (under load the scan often arrives
        before tf for its stamp)."""
        if self._scan_used == scan.header.stamp:
            return None
        laser_pose, why = self.map_frame.laser_pose(scan.header.frame_id, scan.header.stamp, classified)
        if laser_pose is None:
            rospy.logwarn_throttle(5.0, f"explorer: cannot place the scan: {why}")
            return None
        self._scan_used = scan.header.stamp
        stamp = scan.header.stamp.to_sec()
        grid_scan = self.mission.grid_points(scan.ranges, scan.angle_min, scan.angle_increment, scan.range_min,
                                             scan.range_max, stamp)
        return PlacedScan(laser_pose, classified, grid_scan, stamp)

    def image(self, image, info: Optional[CameraInfo]) -> Optional[ImageInput]:
        """An Image or CompressedImage as pixels, camera model and camera pose (None, with a named error, when it
        does not add up or cannot be placed)."""
        pixels, problem = compressed_to_rgb(image) if isinstance(image, CompressedImage) else raw_to_rgb(image)
        if pixels is None:
            rospy.logerr_throttle(10.0, f"explorer: {rospy.resolve_name(self.camera_topic)}: image dropped: "
                                        f"{problem}")
            return None
        intrinsics = self._intrinsics(info, *pixels.shape[1::-1])
        camera = self._camera_pose(image.header.frame_id, image.header.stamp)
        return None if camera is None else ImageInput(pixels, intrinsics, camera)

    def seed(self, msg: OccupancyGrid) -> None:
        """Start the grid (and the own localiser's map) from a prebuilt map in the explorer's frame."""
        topic = rospy.resolve_name(self.p["prebuilt_map_topic"])
        frame = self.map_frame.frame
        if msg.header.frame_id.lstrip("/") not in ("", frame):
            rospy.logerr(f"explorer: {topic}: map in frame {msg.header.frame_id!r}, not {frame!r}: ignored")
            return
        problem = occupancy_grid_problem(msg)
        if problem is not None:
            rospy.logerr(f"explorer: {topic}: map ignored: {problem}")
            return
        self.mission.model.seed_map(occupancy_grid_to_grid(msg))
        self.map_frame.seed(self.mission.model.grid)
        rospy.loginfo(f"explorer: grid seeded from {topic} ({msg.info.width}x{msg.info.height} cells at "
                      f"{msg.info.resolution:.3f} m)")

    def _intrinsics(self, info: Optional[CameraInfo], width: int, height: int) -> Intrinsics:
        """The camera model from CameraInfo, or from ~camera_fov while there is none or it does not add up."""
        topic = rospy.resolve_name(self.p["camera_info_topic"])
        problem = Intrinsics.problem_with(info.K, info.width, info.height) if info is not None else None
        if info is not None and problem is None:
            return Intrinsics.from_k(info.K, info.width, info.height).scaled_to(width, height)
        if problem is not None:
            rospy.logerr_throttle(30.0, f"explorer: {topic}: CameraInfo ignored: {problem}; assuming a "
                                        f"{self.p['camera_fov']:.3f} rad field of view (~camera_fov)")
        else:
            rospy.logwarn_throttle(30.0, f"explorer: no CameraInfo on {topic}; assuming a "
                                         f"{self.p['camera_fov']:.3f} rad field of view (~camera_fov)")
        return Intrinsics.from_fov(width, height, self.p["camera_fov"])

    def _camera_pose(self, frame: str, stamp) -> Optional[CameraPose]:
        """Where the camera was when the image was taken (the latest pose if tf cannot say yet)."""
        place, why = self.map_frame.camera(frame, stamp)
        if place is None:
            rospy.logwarn_throttle(5.0, f"explorer: cannot place the image: {why}")
            return None
        x, y, z, heading = place
        return CameraPose(x, y, heading, z)
