"""The explorer node's parameters, and how they become the core's configs."""
from __future__ import annotations

from typing import Any, Dict, Tuple

from minitask5.driven import TILE_CLEARANCE
from minitask5.explorer.behaviours import BehaviourConfig
from minitask5.explorer.localisation import MODES as LOCALISE_MODES
from minitask5.explorer.model import ModelConfig
from minitask5.mapping.coverage import CoverageConfig
from minitask5.mapping.frontiers import FrontierConfig
from minitask5.mapping.occupancy import GridConfig
from minitask5.common.params import ParamSpec
from minitask5.robot import INSCRIBED_RADIUS
from minitask5.scan import NO_RETURN_ZERO_MODES
from minitask5.perception.blobs import BlobConfig, ColorClass
from minitask5.perception.objects import MemoryConfig

P = ParamSpec
EXPLORER_PARAMS: Tuple[ParamSpec, ...] = (
    # topics and frames
    P("camera_topic", str, "camera/rgb/image_raw", "-", "Image topic (camera/color/image_raw on a real TurtleBot3)."),
    P("camera_transport", str, "raw", "-", "How images come: raw (sensor_msgs/Image on ~camera_topic) or compressed "
      "(sensor_msgs/CompressedImage on ~camera_topic/compressed, as image_transport and the Waffle Pi's "
      "raspicam_node send them).", choices=("raw", "compressed")),
    P("camera_info_topic", str, "camera/rgb/camera_info", "-", "CameraInfo topic of the camera."),
    P("camera_fov", float, 1.085, "rad", "Horizontal field of view assumed while no CameraInfo has arrived "
      "(the waffle's RealSense R200).", 0.1, 3.1),
    P("global_frame", str, "map", "-", "Frame of the map, of goals and of what is reported (see localise)."),
    P("odom_frame", str, "odom", "-", "The odometry frame (the fallback global frame with localise never)."),
    P("robot_base_frame", str, "base_footprint", "-", "The robot's base frame."),
    P("localise", str, "auto", "-", "Where global_frame -> odom_frame comes from: auto (from tf when another node "
      "publishes it within localise_wait, e.g. amcl or SLAM; else the explorer matches each scan to the walls it "
      "has mapped and publishes it), always (its own), never (tf only; without it, work in odom_frame).",
      choices=LOCALISE_MODES),
    P("localise_wait", float, 3.0, "s", "With localise auto: how long to wait for another node's global frame "
      "before localising itself.", 0.0),
    P("localise_reach", float, 4.0, "m", "Own localisation: walls within this of the robot are matched against.",
      0.5),
    P("initial_pose_x", float, 0.0, "m", "Own localisation: where the robot starts in global_frame (as amcl's "
      "initial_pose_x)."),
    P("initial_pose_y", float, 0.0, "m", "Own localisation: likewise, y."),
    P("initial_pose_a", float, 0.0, "rad", "Own localisation: the robot's starting heading in global_frame."),
    P("transform_tolerance", float, 0.1, "s", "Own localisation: global_frame -> odom_frame is dated this far "
      "ahead, so that lookups at the latest time succeed (as amcl's transform_tolerance).", 0.0, 1.0),
    P("move_base_action", str, "move_base", "-", "Name of the move_base action server."),
    P("prebuilt_map_topic", str, "", "-", "A map (nav_msgs/OccupancyGrid, e.g. /map from map_server) to start the grid "
      "from; '' explores from scratch."),
    # timing
    P("no_return_zero", str, "auto", "-", "Whether 0.0 readings mean no return (free up to the range), as the "
      "TurtleBot3's LDS-01 driver sends them: auto (yes for a scan that holds a 0.0, which Gazebo never sends), "
      "true, or false (a 0.0 is no reading).", choices=NO_RETURN_ZERO_MODES),
    P("scan_timeout", float, 0.6, "s", "A scan older than this is stale: direct driving stops and the goal is "
      "cancelled until a fresh one arrives (never driving blind).", 0.05),
    P("camera_timeout", float, 1.0, "s", "Once the camera has sent 10 usable images, this long without a usable one "
      "(none, frozen or dark) stops the robot and cancels the goal until one comes (tiles are seen only by the "
      "camera); 0: never.", 0.0),
    P("camera_min_brightness", float, 30.0, "0-255", "Mean pixel value below which a frame is too dark to use.",
      0.0, 255.0),
    P("rate", float, 10.0, "Hz", "Decision cycles per second.", 1.0, 50.0),
    P("time_limit", float, 600.0, "s", "Sim time after which the mission ends (0: no limit).", 0.0),
    P("progress_log_period", float, 10.0, "s", "Period of the progress line on the console.", 0.5),
    P("keep_alive", bool, False, "-", "Keep the node running after the mission ends."),
    P("return_home", bool, False, "-", "When the mission ends (explored, time_limit), drive back to the start pose "
      "through move_base before exiting."),
    P("return_timeout", float, 120.0, "s", "Give up returning home after this long.", 1.0),
    P("report_path", str, "", "-", "Report JSON ('' = $ROS_HOME/minitask5/report.json); a PNG is written beside it."),
    # mapping
    P("resolution", float, 0.05, "m", "Cell size of the explorer's grid.", 0.01, 1.0),
    P("map_beams", int, 0, "-", "Beams of each scan the grid takes, evenly spaced (0: all; the original design "
      "took 16).", 0),
    P("map_update_period", float, 0.0, "s", "Shortest time between two grid updates (0: every decision cycle; the "
      "original design updated once a second).", 0.0),
    P("camera_range", float, 2.5, "m", "Range within which camera coverage counts a cell as searched.", 0.5),
    P("robot_radius", float, INSCRIBED_RADIUS, "m", "Clearance the planner keeps from obstacles (keep equal to "
      "move_base's inscribed radius).", 0.05),
    P("keepout_radius", float, 0.27, "m", "Clearance from tiles that goals keep (the body can turn on the spot "
      "there).", 0.05),
    P("tile_clearance", float, round(TILE_CLEARANCE, 3), "m",
      "Closest the planner's paths come to a tile: half the body's width plus "
      "0.05 m (keep equal to the navigator's).", 0.16),
    P("turn_clearance", float, 0.28, "m", "Goals keep this far from obstacles where the area allows, so that the "
      "body can turn on the spot there (the waffle's corners swing out to 0.26 m).", 0.05),
    P("goal_xy_tolerance", float, 0.0, "m", "How far short of a goal move_base may stop (its xy_goal_tolerance, "
      "e.g. 0.25): a frontier goal faces its frontier only where the body can turn anywhere on that last stretch "
      "of the way, else it keeps the heading the robot arrives with; 0: always faces its frontier (the arrival "
      "heading led a robot into a pocket it could not turn out of on hard_1).", 0.0),
    P("keepout_margin", float, 0.05, "m", "~keepout and ~keepout_cloud hold the tiles grown by this much, except "
      "within tile_clearance of the driven path (the way in stays a way out): move_base keeps the footprint's "
      "edge off a lethal cell's centre, not off the cell, and drove onto tiles through strips beside them "
      "without it (mission.launch sets 0: the embedded navigator keeps tile_clearance).", 0.0),
    P("keepout_cloud_height", float, 0.1, "m", "Height of the ~keepout_cloud points (inside an obstacle layer's "
      "min/max_obstacle_height).", 0.0),
    # behaviours
    P("obstacle_distance", float, 0.30, "m", "Front sector range (from the laser) that triggers avoid-obstacle.",
      0.05, 2.0, live=True),
    P("obstacle_on_turns", bool, False, "-", "True: a return within obstacle_distance ahead triggers avoid-obstacle "
      "while the robot turns on the spot too (the original design); false: only while it drives or stands, as a "
      "turn on the spot sweeps the front sector over things beside the body without nearing them.", live=True),
    P("back_obstacle_distance", float, 0.20, "m", "Rear sector range that stops a reverse.", 0.05, 2.0, live=True),
    P("blue_escape_count", int, 3, "-", "Tile triggers in a row before a full turn-around.", 1),
    P("approach_speed", float, 0.2, "m/s", "Approach speed toward a new object.", 0.01, 0.26, live=True),
    P("approach_slow_speed", float, 0.1, "m/s", "Approach speed within approach_slow_distance.", 0.01, 0.26,
      live=True),
    P("approach_slow_distance", float, 0.75, "m", "Distance to the object below which the approach slows.", 0.1,
      5.0, live=True),
    P("stop_distance", float, 0.5, "m", "Distance to the object at which the approach stops.", 0.2, 3.0, live=True),
    P("approach_timeout", float, 25.0, "s", "Give up an approach after this long.", 1.0),
    P("approach_found_objects", bool, False, "-", "Drive on to stop_distance after an object is announced (the "
      "original design); false ends the approach at the announcement and exploring resumes.", live=True),
    P("detection_range", float, 3.5, "m", "Objects estimated farther than this are not approached yet.", 0.5,
      10.0, live=True),
    P("min_sightings", int, 3, "-", "Sightings before an object counts as found.", 1),
    P("association_radius", float, 0.6, "m", "Sightings of one class nearer than this are one object.", 0.05),
    P("apart_radius", float, 0.4, "m", "Two blobs of one class in one image whose sightings lie farther apart than "
      "this, with a gap between them that shows what is behind them, are two objects, however near (never "
      "averaged or merged into one).", 0.05),
    P("frontier_scoring", str, "path_gain", "-", "Frontier choice: path_gain, explore_lite or nearest.",
      choices=("path_gain", "explore_lite", "nearest")),
    P("min_frontier_size", float, 0.3, "m", "Smaller laser frontiers are ignored.", 0.0),
    P("gain_weight", float, 1.5, "m/m^2", "path_gain scoring: metres of path one square metre of what a target "
      "may reveal is worth (unknown area near a frontier, unseen area of a camera target).", 0.0),
    P("gain_radius", float, 1.5, "m", "path_gain scoring: radius around a frontier goal within which the unknown "
      "area in line of sight (not behind mapped walls) counts as its gain.", 0.1),
    P("min_unknown_pocket", float, 0.25, "m^2", "Frontiers that border only enclosed pockets of unknown smaller than "
      "this (specks the laser missed, ringed by mapped cells) are ignored.", 0.0),
    P("min_unseen_area", float, 0.3, "m^2", "Smaller areas not yet seen by the camera are ignored.", 0.0),
    P("sweep_min_area", float, 0.1, "m^2", "When no larger target is left, unseen areas of at least this much "
      "that one view takes in are looked at too (slivers behind boxes, at wall feet; 0: never) ...", 0.0),
    P("sweep_until", float, 0.8, "m^2", "... while more than this much of the floor a path reaches is unseen by "
      "the camera ...", 0.0),
    P("sweep_reach", float, 3.0, "m", "... those whose view lies within this path length of the robot first; "
      "when none is that near, the nearest beyond it (each sliver is looked at once).", 0.0),
    P("unseen_join", float, 1.0, "m", "Pieces of floor the camera has not seen that lie nearer each other than "
      "this count as one area (0: each piece alone).", 0.0),
    P("blacklist_tolerance", float, 0.4, "m", "A goal this near a reached or failed one is the same goal.", 0.0),
    P("goal_retries", int, 2, "-", "A failed goal (aborted, timed out, stalled) is tried again this many times, "
      "after other targets, before it is given up for good; one still given up at the end makes the mission "
      "end 'unreachable', naming it in the report.", 0),
    P("goal_retry_after", float, 60.0, "s", "A failed goal is kept out this long after its first failure, twice "
      "as long after its second, and so on (tried at once when nothing else is left).", 0.0),
    P("goal_reselect_period", float, 2.0, "s", "How often the active goal is checked for still being useful.", 0.1),
    P("goal_timeout", float, 90.0, "s", "A goal active this long is cancelled and blacklisted (a hung move_base).",
      1.0),
    P("goal_min_speed", float, 0.1, "m/s", "A goal whose path is long may stay active as long as its path takes at "
      "this speed, when that is longer than goal_timeout (0: goal_timeout alone).", 0.0),
    P("goal_stall_time", float, 30.0, "s", "A goal during which the robot drives under 0.1 m for this long is "
      "cancelled and blacklisted (a move_base that is stuck but does not say so).", 1.0),
    P("wedge_time", float, 20.0, "s", "A goal that fails (aborted, stalled) after the robot drove under 0.1 m "
      "for this long leaves it wedged: it backs out along the way it came before the next goal.", 1.0),
    P("back_out_distance", float, 0.4, "m", "How far a wedged robot backs out along the way it came (0: never).",
      0.0),
    P("goal_max_interruptions", int, 4, "-", "A target interrupted this many times (e.g. by obstacle avoidance in a "
      "tight spot) with the robot no nearer to it each time it is sent again is blacklisted.", 1),
    P("done_patience", float, 3.0, "s", "Nothing left to explore for this long ends the mission.", 0.0),
    P("stuck_timeout", float, 120.0, "s", "Driving under 0.1 m and finding nothing for this long ends the mission "
      "as stuck (0: never).", 0.0),
    # the original design's habits, off by default (config/original_design.yaml turns them on)
    P("goal_hold_time", float, 0.0, "s", "> 0: cancel every move_base goal this long after sending it and choose "
      "again (the original design ran move_base for 1 s at a time).", 0.0),
    P("spin_every_distance", float, 0.0, "m", "> 0: turn a full circle on the spot after driving this far "
      "(the original design spun every 5 m).", 0.0),
    P("start_spin_speed", float, 1.5, "rad/s", "> 0: at the start, look round on the spot at this turn rate (all "
      "but the camera's field of view of a circle) before the first goal.", 0.0, 1.82),
    P("reachable_targets_only", bool, True, "-", "Only frontiers the explorer's own grid shows a way to; false "
      "sends the nearest ones regardless and lets move_base fail on them (the original design, whose coarse "
      "grid closed doorways)."),
    P("known_object_rule", str, "distance", "-", "When a blob is an object already found: distance (near a found "
      "one of its class) or cardinal (a found one of its class lies in the same cardinal direction, as the "
      "original design did).", choices=("distance", "cardinal")),
    # testing
    P("fault_error_every", float, 0.0, "s", "Injected fault: a decision cycle raises an exception every this many "
      "s of sim time, to see that the mission goes on (0: never).", 0.0),
    # colour thresholds, OpenCV HSV: hue 0..180 (red wraps around 0), saturation and value 0..255
    P("red_hue_low_max", int, 5, "hue", "Red is hue 0..this (the low end of the hue circle).", 0, 180, live=True),
    P("red_hue_high_min", int, 172, "hue", "Red is also hue this..180 (the high end).", 0, 180, live=True),
    P("red_min_saturation", int, 180, "-", "Minimum saturation of red (brick walls are less saturated).", 0, 255,
      live=True),
    P("red_min_value", int, 40, "-", "Minimum value (brightness) of red.", 0, 255, live=True),
    P("green_hue_min", int, 45, "hue", "Green is hue green_hue_min..green_hue_max.", 0, 180, live=True),
    P("green_hue_max", int, 80, "hue", "Upper hue of green.", 0, 180, live=True),
    P("green_min_saturation", int, 120, "-", "Minimum saturation of green.", 0, 255, live=True),
    P("green_min_value", int, 40, "-", "Minimum value (brightness) of green.", 0, 255, live=True),
    P("blue_hue_min", int, 105, "hue", "Blue (tiles) is hue blue_hue_min..blue_hue_max.", 0, 180, live=True),
    P("blue_hue_max", int, 130, "hue", "Upper hue of blue.", 0, 180, live=True),
    P("blue_min_saturation", int, 150, "-", "Minimum saturation of blue.", 0, 255, live=True),
    P("blue_min_value", int, 40, "-", "Minimum value (brightness) of blue.", 0, 255, live=True),
    P("min_blob_area", float, 0.0008, "image", "Smallest red/green blob, as a fraction of the image's pixels.",
      0.0, 0.5, live=True),
    P("one_blob_per_colour", bool, False, "-", "One centroid per colour mask, no clean-up or shape rules (the "
      "original design's detector, for comparison): two objects in view become one.", live=True),
)


def blob_config(p: Dict[str, Any]) -> BlobConfig:
    """Colour classes and the minimum blob area from the parameters."""
    classes = {
        "red": ColorClass(((0, p["red_hue_low_max"]), (p["red_hue_high_min"], 180)), p["red_min_saturation"],
                          p["red_min_value"]),
        "green": ColorClass(((p["green_hue_min"], p["green_hue_max"]),), p["green_min_saturation"],
                            p["green_min_value"]),
        "blue": ColorClass(((p["blue_hue_min"], p["blue_hue_max"]),), p["blue_min_saturation"],
                           p["blue_min_value"]),
    }
    return BlobConfig(classes=classes, min_area_fraction=p["min_blob_area"], one_per_class=p["one_blob_per_colour"])


def model_config(p: Dict[str, Any]) -> ModelConfig:
    """The world model's config from the parameters."""
    return ModelConfig(
        grid=GridConfig(resolution=p["resolution"]),
        coverage=CoverageConfig(max_range=p["camera_range"]),
        frontiers=FrontierConfig(min_size=p["min_frontier_size"], scoring=p["frontier_scoring"],
                                 gain_weight=p["gain_weight"],
                                 gain_radius=p["gain_radius"], min_pocket=p["min_unknown_pocket"]),
        blobs=blob_config(p),
        memory=MemoryConfig(association_radius=p["association_radius"], min_sightings=p["min_sightings"],
                            merge_radius=p["association_radius"] + ModelConfig.found_margin),
        apart_radius=p["apart_radius"],
        min_unseen_area=p["min_unseen_area"], sweep_min_area=p["sweep_min_area"],
        sweep_until=p["sweep_until"], sweep_reach=p["sweep_reach"], unseen_join=p["unseen_join"],
        detection_range=p["detection_range"],
        robot_radius=p["robot_radius"], keepout_radius=p["keepout_radius"], tile_clearance=p["tile_clearance"],
        known_object_rule=p["known_object_rule"],
        turn_clearance=p["turn_clearance"], goal_xy_tolerance=p["goal_xy_tolerance"],
        reachable_targets_only=p["reachable_targets_only"],
        map_update_period=p["map_update_period"])


def behaviour_config(p: Dict[str, Any]) -> BehaviourConfig:
    """The behaviours' config from the parameters."""
    return BehaviourConfig(
        obstacle_distance=p["obstacle_distance"], back_obstacle_distance=p["back_obstacle_distance"],
        obstacle_on_turns=p["obstacle_on_turns"],
        blue_escape_count=p["blue_escape_count"], approach_speed=p["approach_speed"],
        approach_slow_speed=p["approach_slow_speed"], approach_slow_distance=p["approach_slow_distance"],
        stop_distance=p["stop_distance"], approach_timeout=p["approach_timeout"],
        approach_found_objects=p["approach_found_objects"],
        goal_reselect_period=p["goal_reselect_period"], goal_timeout=p["goal_timeout"],
        goal_min_speed=p["goal_min_speed"],
        goal_stall_time=p["goal_stall_time"], wedge_time=p["wedge_time"],
        back_out_distance=p["back_out_distance"], goal_max_interruptions=p["goal_max_interruptions"],
        done_patience=p["done_patience"], blacklist_tolerance=p["blacklist_tolerance"],
        goal_retries=p["goal_retries"], goal_retry_after=p["goal_retry_after"],
        goal_hold_time=p["goal_hold_time"], spin_every_distance=p["spin_every_distance"],
        start_spin_speed=p["start_spin_speed"])
