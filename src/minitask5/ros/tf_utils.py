"""tf2 helpers: planar poses of frames, with errors that say which transform is missing."""
from __future__ import annotations

import math
from typing import Optional, Tuple

import rospy
import tf2_ros
from geometry_msgs.msg import Pose, Quaternion

from minitask5.common.geometry import Pose as Pose2  # (x, y, yaw); Pose here is geometry_msgs' message


def yaw_of(q: Quaternion) -> float:
    """Heading (rad) of a quaternion, about z."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def quaternion_of(yaw: float) -> Quaternion:
    return Quaternion(0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def pose2_of(pose: Pose) -> Pose2:
    return pose.position.x, pose.position.y, yaw_of(pose.orientation)


def lookup_pose2(buffer: tf2_ros.Buffer, target: str, source: str, stamp: Optional[rospy.Time] = None,
                 timeout: float = 0.0) -> Tuple[Optional[Pose2], str]:
    """Pose (x, y, yaw) of frame ``source`` in ``target`` at ``stamp`` (latest if None), or (None, why).

    A stamp the buffer cannot serve falls back to the latest transform.
    """
    when = stamp if stamp is not None else rospy.Time(0)
    try:
        tf = buffer.lookup_transform(target, source, when, rospy.Duration(timeout))
    except (tf2_ros.ExtrapolationException,) as err:
        if stamp is None:
            return None, f"no transform {target} -> {source}: {err}"
        return lookup_pose2(buffer, target, source, None, 0.0)
    except (tf2_ros.LookupException, tf2_ros.ConnectivityException) as err:
        return None, f"no transform {target} -> {source}: {err}"
    t = tf.transform
    return (t.translation.x, t.translation.y, yaw_of(t.rotation)), ""
