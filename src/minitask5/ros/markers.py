"""RViz markers of what the explorer knows: found objects, and the targets it may drive to."""
from __future__ import annotations

from typing import Sequence

import rospy
from visualization_msgs.msg import Marker, MarkerArray

from minitask5.explorer.targets import Target
from minitask5.perception.objects import TrackedObject
from minitask5.ros.tf_utils import quaternion_of

OBJECT_RGB = {"red": (0.9, 0.1, 0.1), "green": (0.1, 0.8, 0.1)}
TARGET_RGB = {"frontier": (1.0, 0.55, 0.0), "unseen": (0.2, 0.5, 1.0), "sliver": (0.5, 0.7, 1.0)}


def object_markers(objects: Sequence[TrackedObject], frame: str) -> MarkerArray:
    """A cylinder in its colour and a text label ("green 1") per found object, at its estimated position."""
    markers = MarkerArray()
    stamp = rospy.Time.now()
    for i, obj in enumerate(objects):
        for kind, offset in ((Marker.CYLINDER, 0), (Marker.TEXT_VIEW_FACING, 1000)):
            m = Marker()
            m.header.frame_id, m.header.stamp = frame, stamp
            m.ns, m.id, m.type, m.action = "objects", i + offset, kind, Marker.ADD
            m.pose.position.x, m.pose.position.y = obj.x, obj.y
            m.pose.position.z = 0.25 if kind == Marker.CYLINDER else 0.8
            m.pose.orientation.w = 1.0
            m.scale.x = m.scale.y = 0.3
            m.scale.z = 0.5 if kind == Marker.CYLINDER else 0.25
            m.color.r, m.color.g, m.color.b = OBJECT_RGB.get(obj.cls, (0.5, 0.5, 0.5))
            m.color.a = 1.0
            m.text = f"{obj.cls} {obj.number}"
            markers.markers.append(m)
    return markers


def target_markers(targets: Sequence[Target], frame: str, most: int = 50) -> MarkerArray:
    """Every target as an arrow at its goal pose (laser frontiers orange, areas the camera has not seen
    blue; the best one larger), after a DELETEALL so that old ones vanish."""
    clear = Marker()
    clear.action = Marker.DELETEALL
    markers = MarkerArray(markers=[clear])
    stamp = rospy.Time.now()
    for i, target in enumerate(targets[:most]):
        m = Marker()
        m.header.frame_id, m.header.stamp = frame, stamp
        m.ns, m.id, m.type, m.action = "targets", i, Marker.ARROW, Marker.ADD
        m.pose.position.x, m.pose.position.y = target.x, target.y
        m.pose.orientation = quaternion_of(target.yaw)
        size = 0.4 if i == 0 else 0.25
        m.scale.x, m.scale.y, m.scale.z = size, 0.05, 0.05
        m.color.r, m.color.g, m.color.b = TARGET_RGB.get(target.kind, (0.5, 0.5, 0.5))
        m.color.a = 1.0
        markers.markers.append(m)
    return markers
