"""The explorer node's parameters, and how they become the core's configs."""
from __future__ import annotations

from typing import Tuple

from minitask5.params import ParamSpec

P = ParamSpec
EXPLORER_PARAMS: Tuple[ParamSpec, ...] = (
    # topics and frames
    P("camera_topic", str, "camera/rgb/image_raw", "-", "Image topic (camera/color/image_raw on a real TurtleBot3)."),
    P("camera_info_topic", str, "camera/rgb/camera_info", "-", "CameraInfo topic of the camera."),
    P("global_frame", str, "map", "-", "Frame of the map; falls back to odom_frame (with a warning) when absent."),
    P("odom_frame", str, "odom", "-", "Fallback global frame without a localiser."),
    P("robot_base_frame", str, "base_footprint", "-", "The robot's base frame."),
    P("move_base_action", str, "move_base", "-", "Name of the move_base action server."),
    # timing
    P("rate", float, 10.0, "Hz", "Decision cycles per second.", 1.0, 50.0),
    P("time_limit", float, 600.0, "s", "Sim time after which the mission ends (0: no limit).", 0.0),
    P("progress_log_period", float, 10.0, "s", "Period of the progress line on the console.", 0.5),
    P("keep_alive", bool, False, "-", "Keep the node running after the mission ends."),
    P("report_path", str, "", "-", "Report JSON ('' = $ROS_HOME/minitask5/report.json); a PNG is written beside it."),
    # mapping
    P("resolution", float, 0.05, "m", "Cell size of the explorer's grid.", 0.01, 1.0),
    P("camera_range", float, 2.5, "m", "Range within which camera coverage counts a cell as searched.", 0.5),
    P("robot_radius", float, 0.18, "m", "Clearance the planner keeps from obstacles (keep equal to move_base's).",
      0.05),
    P("keepout_radius", float, 0.27, "m", "Clearance the planner keeps from tiles (keep equal to move_base's).",
      0.05),
    # behaviours
    P("obstacle_distance", float, 0.30, "m", "Front sector range (from the laser) that triggers avoid-obstacle.",
      0.05),
    P("back_obstacle_distance", float, 0.20, "m", "Rear sector range that stops a reverse.", 0.05),
    P("blue_escape_count", int, 3, "-", "Tile triggers in a row before a full turn-around.", 1),
    P("approach_speed", float, 0.2, "m/s", "Approach speed toward a new object.", 0.01, 0.26),
    P("approach_slow_speed", float, 0.1, "m/s", "Approach speed within approach_slow_distance.", 0.01, 0.26),
    P("approach_slow_distance", float, 0.75, "m", "Distance to the object below which the approach slows.", 0.1),
    P("stop_distance", float, 0.5, "m", "Distance to the object at which the approach stops.", 0.2),
    P("approach_timeout", float, 25.0, "s", "Give up an approach after this long.", 1.0),
    P("detection_range", float, 3.5, "m", "Objects estimated farther than this are not approached yet.", 0.5),
    P("min_sightings", int, 3, "-", "Sightings before an object counts as found.", 1),
    P("association_radius", float, 0.6, "m", "Sightings of one class nearer than this are one object.", 0.05),
    P("frontier_scoring", str, "path_gain", "-", "Frontier choice: path_gain, explore_lite or nearest.",
      choices=("path_gain", "explore_lite", "nearest")),
    P("min_frontier_size", float, 0.3, "m", "Smaller laser frontiers are ignored.", 0.0),
    P("min_unseen_area", float, 0.3, "m^2", "Smaller areas not yet seen by the camera are ignored.", 0.0),
    P("blacklist_tolerance", float, 0.4, "m", "A goal this near a failed one is not tried again.", 0.0),
    P("goal_reselect_period", float, 2.0, "s", "How often the active goal is checked for still being useful.", 0.1),
    P("goal_timeout", float, 90.0, "s", "A goal active this long is cancelled and blacklisted (a hung move_base).",
      1.0),
    P("done_patience", float, 3.0, "s", "Nothing left to explore for this long ends the mission.", 0.0),
)
