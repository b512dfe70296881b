"""The explorer's global frame through tf, or through its own scan matching (then it publishes
``~global_frame -> ~odom_frame`` itself), chosen as :mod:`minitask5.explorer.localisation` says.

Every pose the explorer needs (robot, laser at a scan's stamp, camera at an image's stamp) comes
from here, in :attr:`MapFrame.frame`.
"""
from __future__ import annotations

import math
from typing import Callable, Optional, Tuple

import rospy
import tf2_ros
import yaml
from geometry_msgs.msg import TransformStamped

from minitask5.explorer.localisation import ODOMETRY, OWN, TF, localisation_source
from minitask5.mapping.occupancy import OccupancyGrid
from minitask5.mapping.scan_match import MatchConfig, ScanMatcher
from minitask5.ros.tf_utils import Pose2, lookup_pose2, quaternion_of
from minitask5.scan import ScanPoints, compose, inverse_pose

TF_ERRORS = (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException)
# (x, y, z, heading) of a camera: position (m) and the direction its optical axis looks in (rad)
CameraPlace = Tuple[float, float, float, float]


def optical_heading(q) -> float:
    """Heading (rad) of the axis a frame with rotation ``q`` looks along: z for an optical frame, else x."""
    zx, zy = 2 * (q.x * q.z + q.w * q.y), 2 * (q.y * q.z - q.w * q.x)
    if math.hypot(zx, zy) < 1e-6:  # a frame that looks along x (not an optical frame)
        zx, zy = 1 - 2 * (q.y * q.y + q.z * q.z), 2 * (q.x * q.y + q.w * q.z)
    return math.atan2(zy, zx)


class MapFrame:
    def __init__(self, tf_buffer: tf2_ros.Buffer, p: dict, log: Callable[[str], None] = rospy.loginfo):
        self.tf = tf_buffer
        self.p = p
        self.log = log
        self.global_frame, self.odom_frame, self.base = p["global_frame"], p["odom_frame"], p["robot_base_frame"]
        self.source: Optional[str] = None
        self.matcher = ScanMatcher(MatchConfig())
        self.initial_pose = (p["initial_pose_x"], p["initial_pose_y"], p["initial_pose_a"])
        self._first_try: Optional[float] = None
        self._broadcaster: Optional[tf2_ros.TransformBroadcaster] = None
        self._checked_rival = -math.inf

    @property
    def frame(self) -> str:
        """The frame the explorer works and reports in."""
        return self.odom_frame if self.source == ODOMETRY else self.global_frame

    @property
    def own(self) -> bool:
        return self.source == OWN

    def ready(self, now: float) -> bool:
        """Whether the source is chosen (choosing it once the inputs allow)."""
        if self.source is not None:
            return True
        self._first_try = now if self._first_try is None else self._first_try
        on_global, _ = lookup_pose2(self.tf, self.global_frame, self.base)
        on_odom, _ = lookup_pose2(self.tf, self.odom_frame, self.base)
        self.source = localisation_source(self.p["localise"], on_global is not None, on_odom is not None,
                                          now - self._first_try, self.p["localise_wait"])
        if self.source == OWN:
            x, y, yaw = self.initial_pose
            self.matcher.correction = compose(self.initial_pose, inverse_pose(*on_odom))
            self._broadcaster = tf2_ros.TransformBroadcaster()
            self.log(f"explorer: no {self.global_frame} -> {self.odom_frame} from anyone: localising by scan "
                     f"matching, publishing it, starting at ({x:.2f}, {y:.2f}, {yaw:.2f}) (~initial_pose_*)")
        elif self.source == TF:
            self.log(f"explorer: {self.global_frame} frame from tf (a localiser runs)")
        elif self.source == ODOMETRY:
            rospy.logwarn(f"explorer: no {self.global_frame} frame and ~localise is never: working in "
                          f"{self.odom_frame}; odometry drift is not corrected")
        return self.source is not None

    def pose(self, child: str, stamp: Optional[rospy.Time] = None) -> Tuple[Optional[Pose2], str]:
        """Pose of ``child`` in :attr:`frame` at ``stamp`` (latest if None), or None and why."""
        if not self.own:
            return lookup_pose2(self.tf, self.frame, child, stamp)
        odom_pose, why = lookup_pose2(self.tf, self.odom_frame, child, stamp)
        return (compose(self.matcher.correction, odom_pose), "") if odom_pose is not None else (None, why)

    def laser_pose(self, frame: str, stamp: rospy.Time, scan: ScanPoints) -> Tuple[Optional[Pose2], str]:
        """Where the laser was for ``scan``: from tf, or matched to the walls (updating map -> odom)."""
        if not self.own:
            return lookup_pose2(self.tf, self.frame, frame, stamp)
        odom_pose, why = lookup_pose2(self.tf, self.odom_frame, frame, stamp)
        if odom_pose is None:
            return None, why
        return self.matcher.pose_for(odom_pose, scan, reach=self.p["localise_reach"]), ""

    def seed(self, grid: OccupancyGrid) -> None:
        """A prebuilt map's walls are matched against too."""
        self.matcher.seed(grid)

    def camera(self, frame: str, stamp: rospy.Time) -> Tuple[Optional[CameraPlace], str]:
        """Where the camera frame was at ``stamp`` (the latest place if tf cannot say yet), in :attr:`frame`."""
        parent = self.odom_frame if self.own else self.frame
        try:
            tf = self.tf.lookup_transform(parent, frame, stamp)
        except TF_ERRORS:
            try:  # a frame newer than the latest transform: a turning robot makes this error small
                tf = self.tf.lookup_transform(parent, frame, rospy.Time(0))
            except TF_ERRORS as err:
                return None, f"no transform {parent} -> {frame}: {err}"
        t = tf.transform.translation
        x, y, heading = t.x, t.y, optical_heading(tf.transform.rotation)
        if self.own:
            x, y, heading = compose(self.matcher.correction, (x, y, heading))
        return (x, y, t.z, heading), ""

    def publish(self, now: rospy.Time) -> None:
        """With its own localisation: send global -> odom, dated ahead by ~transform_tolerance (as amcl)."""
        if not self.own or self._broadcaster is None:
            return
        x, y, yaw = self.matcher.correction
        msg = TransformStamped()
        msg.header.stamp = now + rospy.Duration(self.p["transform_tolerance"])
        msg.header.frame_id, msg.child_frame_id = self.global_frame, self.odom_frame
        msg.transform.translation.x, msg.transform.translation.y = x, y
        msg.transform.rotation = quaternion_of(yaw)
        self._broadcaster.sendTransform(msg)
        self._warn_of_rival(now.to_sec())

    def _warn_of_rival(self, now: float) -> None:
        """Two publishers of one transform make tf jump between them: say so (every 10 s)."""
        if now - self._checked_rival < 10.0:
            return
        self._checked_rival = now
        frames = yaml.safe_load(self.tf.all_frames_as_yaml()) or {}
        odom = frames.get(self.odom_frame) or {}
        broadcaster = str(odom.get("broadcaster", ""))
        if broadcaster and broadcaster != rospy.get_name() and odom.get("parent") == self.global_frame:
            rospy.logwarn(f"explorer: {broadcaster} also publishes {self.global_frame} -> {self.odom_frame}; "
                          f"set ~localise to never (or auto) when a localiser runs")
