"""The poses an in-process mission's explorer and navigator see, as the ROS engine's tf tree gives them.

The simulator's ``~localization`` decides who publishes ``map -> odom`` (sim/localiser.py): ``perfect``
(the true poses), ``lagged`` (a correction held for ``localization_period`` s, as AMCL), ``odometry``
(held at the spawn). With ``none`` nobody does, and the explorer localises itself (``~localise`` auto
or always, as ros/localisation.py ``MapFrame``): each scan's laser pose matched to the walls
(mapping/scan_match.py), the correction kept, every other pose (robot, camera, the navigator's laser)
placed with the latest correction, starting from ``~initial_pose_*`` (the spawn, as the evaluation
gives it). With ``none`` and ``~localise: never`` the explorer works in odom. Poses (x, y m, yaw rad)
in the map frame.
"""
from __future__ import annotations

import math
from typing import Dict, List, Tuple

from minitask5.common.geometry import Pose
from minitask5.mapping.scan_match import MatchConfig, ScanMatcher
from minitask5.scan import ScanPoints, compose
from minitask5.sim.localiser import LocaliserModel
from minitask5.sim.simulator import Simulator

Offset = Tuple[float, float, float]  # a sensor's place in base_link (x, y, z m)


class InProcessFrames:
    """Map poses of the robot and its sensors from the simulator's odometry and the chosen localisation."""

    def __init__(self, sim: Simulator, mode: str, period: float, localise: str, initial_pose: Pose,
                 reach: float):
        self.sim = sim
        spawn = sim.world.robot_pose
        self.truth = mode == "perfect"
        self.own = mode == "none" and localise != "never"
        self.reach = reach  # m: the own localiser's ~localise_reach
        self.matcher = ScanMatcher(MatchConfig(), correction=initial_pose) if self.own else None
        self.localiser = None if mode == "none" else LocaliserModel(mode, (spawn.x, spawn.y, spawn.yaw), period)
        self._errors: List[float] = []  # m: distance of each scan's laser pose from the true one

    @property
    def correction(self) -> Pose:
        """``map -> odom`` now: the explorer's own, the fixed one of a mission without localiser, or the
        simulator's (perfect, lagged, odometry)."""
        if self.matcher is not None:
            return self.matcher.correction
        if self.localiser is None:
            return 0.0, 0.0, 0.0  # nobody corrects odometry and the explorer works in odom
        return self.localiser.map_to_odom(self.sim.time, self.sim.map_to_odom())

    def odom_pose(self, offset: Offset = (0.0, 0.0, 0.0)) -> Pose:
        """Odometry pose (odom frame) of a sensor at ``offset`` on the body, as tf odom -> sensor gives it."""
        odom = self.sim.odom
        return compose((odom.x, odom.y, odom.yaw), (offset[0], offset[1], 0.0))

    def place(self, odom_pose: Pose) -> Pose:
        """An odometry pose in the map frame with the correction of now."""
        return compose(self.correction, odom_pose)

    def as_tf(self, odom_pose: Pose, true_pose: Pose) -> Pose:
        """The map pose tf gives, with the correction of now, for a sensor that was at ``odom_pose`` (odom frame)
        and truly at ``true_pose``: the truth itself with a perfect localiser."""
        return true_pose if self.truth else self.place(odom_pose)

    def sensor(self, offset: Offset = (0.0, 0.0, 0.0)) -> Pose:
        """Map pose of the body (or a sensor at ``offset``) now."""
        if self.truth:
            return self.sim.sensor_pose(offset)
        return self.place(self.odom_pose(offset))

    def laser_for_scan(self, odom_pose: Pose, true_pose: Pose, scan: ScanPoints) -> Pose:
        """The laser's map pose for ``scan`` taken at ``odom_pose`` (odom frame): matched to the walls when the
        explorer localises itself (updating the correction), else as tf gives it."""
        pose = self.matcher.pose_for(odom_pose, scan, reach=self.reach) if self.matcher is not None else \
            self.as_tf(odom_pose, true_pose)
        self._errors.append(math.hypot(pose[0] - true_pose[0], pose[1] - true_pose[1]))
        return pose

    def error_stats(self) -> Dict[str, float]:
        """How far (m) the laser poses the explorer placed its scans at were from the truth: mean, max, last."""
        if not self._errors:
            return {"mean_m": 0.0, "max_m": 0.0, "last_m": 0.0}
        return {"mean_m": round(sum(self._errors) / len(self._errors), 3), "max_m": round(max(self._errors), 3),
                "last_m": round(self._errors[-1], 3)}
