"""The navigator node's parameters, and how they become the core's configs."""
from __future__ import annotations

from typing import Any, Dict, Tuple

from minitask5.driven import TILE_CLEARANCE
from minitask5.navigation.controller import ControllerConfig
from minitask5.navigation.faults import NavFaultConfig
from minitask5.navigation.costmap import CostmapConfig
from minitask5.navigation.navigator import NavigatorConfig
from minitask5.navigation.planner import PlannerConfig
from minitask5.navigation.safety import SafetyConfig
from minitask5.common.params import ParamSpec
from minitask5.robot import INSCRIBED_RADIUS
from minitask5.scan import NO_RETURN_ZERO_MODES

P = ParamSpec
NAV_PARAMS: Tuple[ParamSpec, ...] = (
    P("map_topic", str, "/map", "-", "OccupancyGrid to plan on: a prebuilt /map or the explorer's own grid."),
    P("keepout_topic", str, "/explorer/keepout", "-", "OccupancyGrid of forbidden cells (100 = blue tile)."),
    P("global_frame", str, "map", "-", "Frame of plans and goals."),
    P("robot_base_frame", str, "base_footprint", "-", "The robot's base frame."),
    P("controller_frequency", float, 10.0, "Hz", "Control cycles per second.", 1.0, 100.0),
    P("planner_frequency", float, 1.0, "Hz", "Re-planning rate while following a path.", 0.05, 20.0),
    P("xy_goal_tolerance", float, 0.25, "m", "Distance to the goal that counts as reached.", 0.01),
    P("yaw_goal_tolerance", float, 0.17, "rad", "Heading error that counts as reached (3.15 ignores yaw).", 0.01),
    P("planner_patience", float, 5.0, "s", "Time without a valid plan before clearing, then aborting.", 0.1),
    P("progress_timeout", float, 15.0, "s", "Time without progress before aborting (recovery at half).", 1.0),
    P("trap_time", float, 120.0, "s", "After a goal is aborted for no progress, plans avoid the spot where the robot "
      "stood (a 0.15 m disc, priced as inscribed space) for this long, unless no other way is left (0: never).", 0.0),
    P("allow_unknown", bool, True, "-", "Plan through unknown cells, as move_base's planners do."),
    P("unknown_price", float, 2.0, "-", "Path price per metre through unknown cells (free floor is 1).", 1.0),
    P("robot_radius", float, INSCRIBED_RADIUS, "m", "Closest the robot's centre may come to an obstacle's edge (the "
      "waffle's half width + 0.01 m, as move_base's inscribed radius).", 0.05),
    P("tile_clearance", float, round(TILE_CLEARANCE, 3), "m",
      "Closest the robot's centre may come to a tile (half the body's width "
      "plus 0.05 m, so that a 0.45 m strip between a tile and a wall is passable; cells it drove on yield to "
      "0.173 m); beyond it the cost decays as it does beyond robot_radius.", 0.16),
    P("inflation_radius", float, 0.55, "m", "Distance beyond which obstacles add no cost.", 0.05),
    P("cost_scaling_factor", float, 8.0, "1/m", "Decay of inflated cost with distance.", 0.1),
    P("obstacle_range", float, 2.5, "m", "Laser hits nearer than this are marked as obstacles.", 0.1),
    P("raytrace_range", float, 3.0, "m", "Laser beams clear old marks up to this range.", 0.1),
    P("max_vel_x", float, 0.24, "m/s", "Top forward speed when following a path.", 0.01, 0.26),
    P("max_vel_theta", float, 1.6, "rad/s", "Top turning speed.", 0.1, 1.82),
    P("lookahead", float, 0.35, "m", "Pure-pursuit lookahead distance.", 0.05),
    P("safety_horizon", float, 1.0, "s", "How far ahead every command is checked against the scan and tiles.",
      0.1),
    P("safety_margin", float, 0.03, "m", "Clearance kept around the footprint by the safety check.", 0.0),
    P("squeeze_margin", float, 0.01, "m", "Clearance kept round the footprint while crawling through a passage "
      "too narrow for safety_margin (a 0.45 m one leaves 0.07 m a side).", 0.0),
    P("squeeze_speed", float, 0.06, "m/s", "Top speed of that crawl (0: never crawl; stop instead).", 0.0, 0.26),
    P("no_return_zero", str, "auto", "-", "Whether 0.0 readings mean no return (free up to the range), as the "
      "TurtleBot3's LDS-01 driver sends them: auto (yes for a scan that holds a 0.0, which Gazebo never sends), "
      "true, or false (a 0.0 is no reading).", choices=NO_RETURN_ZERO_MODES),
    P("scan_timeout", float, 0.5, "s", "A scan older than this is stale: the robot stops (never drives blind).",
      0.05),
    P("costmap_publish_frequency", float, 1.0, "Hz", "Rate of ~costmap for RViz (0 disables it).", 0.0),
    # injected faults, for testing what drives through this navigator (all off by default)
    P("fault_seed", int, 0, "-", "Seed of the injected faults.", 0),
    P("fault_abort_share", float, 0.0, "-", "Share of accepted goals aborted on purpose, fault_abort_after later.",
      0.0, 1.0),
    P("fault_abort_first", int, 0, "-", "This many goals at least fault_abort_min_distance away are aborted on "
      "purpose, fault_abort_after later: the first ones still running then (a goal that fails once).", 0),
    P("fault_abort_min_distance", float, 0.0, "m", "Goals nearer the robot than this when accepted do not count "
      "for fault_abort_first.", 0.0),
    P("fault_abort_after", float, 2.0, "s", "When a goal picked for an injected abort is aborted.", 0.0),
    P("fault_start_delay", float, 0.0, "s", "Sim time before the action server starts (a move_base that is late).",
      0.0),
    P("fault_error_every", float, 0.0, "s", "A control cycle raises an exception every this many s of sim time, to "
      "see that the node goes on (0: never).", 0.0),
    P("fault_exit_after", float, 0.0, "s", "> 0: the node exits with an error at this sim time, once (roslaunch "
      "respawn brings it back; the restarted node does not exit again).", 0.0),
)


def navigator_config(values: Dict[str, Any]) -> Tuple[NavigatorConfig, CostmapConfig]:
    """The core's configs from validated parameter ``values``."""
    costmap = CostmapConfig(robot_radius=values["robot_radius"], inflation_radius=values["inflation_radius"],
                            cost_scaling_factor=values["cost_scaling_factor"],
                            tile_clearance=values["tile_clearance"],
                            obstacle_range=values["obstacle_range"],
                            raytrace_range=values["raytrace_range"])
    controller = ControllerConfig(max_linear=values["max_vel_x"], max_angular=values["max_vel_theta"],
                                  lookahead=values["lookahead"])
    planner = PlannerConfig(allow_unknown=values["allow_unknown"], unknown_price=values["unknown_price"])
    safety = SafetyConfig(horizon=values["safety_horizon"], margin=values["safety_margin"],
                          squeeze_margin=values["squeeze_margin"], squeeze_speed=values["squeeze_speed"])
    nav = NavigatorConfig(xy_goal_tolerance=values["xy_goal_tolerance"],
                          yaw_goal_tolerance=values["yaw_goal_tolerance"],
                          planner_frequency=values["planner_frequency"],
                          planner_patience=values["planner_patience"],
                          progress_timeout=values["progress_timeout"], trap_time=values["trap_time"],
                          controller=controller, planner=planner, safety=safety)
    return nav, costmap


def nav_fault_config(values: Dict[str, Any]) -> NavFaultConfig:
    """The injected faults from validated parameter ``values``."""
    return NavFaultConfig(abort_share=values["fault_abort_share"], abort_first=values["fault_abort_first"],
                          abort_min_distance=values["fault_abort_min_distance"],
                          abort_after=values["fault_abort_after"],
                          start_delay=values["fault_start_delay"], exit_after=values["fault_exit_after"])
