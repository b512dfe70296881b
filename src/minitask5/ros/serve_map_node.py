"""Node ``serve_map``: ``serve_map FILE.yaml`` serves a map_server map on ``map`` with map_server
when it is installed, else with this package's map_publisher (same topics, latched).

So that launch files can take a prebuilt map on any machine: Debian has no map_server package.
"""
from __future__ import annotations

import os
import shutil
import sys

import rospy


def map_server_binary() -> str:
    """The installed map_server executable, or '' (found through rospack, as rosrun would)."""
    try:
        import rospkg

        libexec = rospkg.RosPack().get_path("map_server")
    except Exception:  # rospkg missing, or no such package: both mean "not installed"
        return ""
    for folder in (os.path.join(libexec, "..", "..", "lib", "map_server"), libexec):
        candidate = os.path.join(folder, "map_server")
        if os.access(candidate, os.X_OK):
            return candidate
    return shutil.which("map_server") or ""


def main() -> None:
    args = rospy.myargv(sys.argv)
    if len(args) != 2:
        print("usage: serve_map MAP.yaml [remappings]", file=sys.stderr)
        sys.exit(2)
    binary = map_server_binary()
    if binary:
        os.execv(binary, [binary] + sys.argv[1:])  # map_server takes the file and the remappings as given
    from minitask5.ros import map_publisher_node

    rospy.init_node("map_server")
    rospy.set_param("~map", os.path.abspath(args[1]))
    rospy.loginfo("serve_map: map_server is not installed; serving with minitask5's map_publisher")
    map_publisher_node.main(initialised=True)
