"""Node ``navigator``: a move_base-compatible action server over the navigation core.

Serves ``move_base`` (move_base_msgs/MoveBaseAction) and ``move_base_simple/goal``
(geometry_msgs/PoseStamped). Subscribes ``~map_topic``, ``~keepout_topic`` (OccupancyGrid)
and ``scan``; uses tf ``~global_frame -> ~robot_base_frame``. Publishes ``cmd_vel``,
``~plan`` (nav_msgs/Path), ``~costmap`` (OccupancyGrid) and ``~heartbeat`` (std_msgs/Header,
the sim time of each control cycle). Parameters: :data:`minitask5.navigation.settings.NAV_PARAMS`.

Callbacks only store what arrives; the control timer does the work.
"""
from __future__ import annotations

import math
import sys
import threading
from typing import Optional, Tuple

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PoseStamped
from move_base_msgs.msg import MoveBaseResult
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import LaserScan

from minitask5.common import gridgeom, gridgraph
from minitask5.common.gridgeom import GridGeometry
from minitask5.guard import CycleGuard, InjectedErrors
from minitask5.navigation.costmap import Costmap
from minitask5.navigation.navigator import Navigator, Output, Status
from minitask5.navigation.faults import NavFaults
from minitask5.navigation.settings import NAV_PARAMS, nav_fault_config, navigator_config
from minitask5.common.params import ParamError, read_params
from minitask5.ros.conversions import occupancy_grid_problem, pose_problem, private_names, store_latest
from minitask5.ros.goal_server import GoalServer
from minitask5.ros.heartbeat import Heartbeat
from minitask5.ros.navigator_io import NavOutputs, ScanIntake
from minitask5.ros.subscriptions import WatchedSubscriber, WatchedSubscribers
from minitask5.ros.tf_utils import Pose2, lookup_pose2, pose2_of
from minitask5.scan import compose


def geometry_of(msg: OccupancyGrid) -> GridGeometry:
    info = msg.info
    return GridGeometry(info.resolution, info.origin.position.x, info.origin.position.y, info.width, info.height)


def grid_data(msg: OccupancyGrid) -> np.ndarray:
    return np.asarray(msg.data, dtype=np.int8).reshape(msg.info.height, msg.info.width)


class NavigatorNode:
    """Wiring only: grids, scans, tf and goals into the :class:`Navigator` core each control cycle; its commands
    and the goal's results out (ros/navigator_io.py)."""

    def __init__(self, values: dict):
        self.p = values
        nav_config, costmap_config = navigator_config(values)
        self.costmap = Costmap(costmap_config)
        self.core = Navigator(self.costmap, nav_config, log=rospy.loginfo)
        self.tf = tf2_ros.Buffer(cache_time=rospy.Duration(30.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf)
        self._active = False
        self._goal_id: Optional[str] = None  # the action goal being driven to; None for a simple goal
        self.intake = ScanIntake(self.costmap, self.tf, values)
        self.heartbeat = Heartbeat()
        self._subscribe(values)
        self.server = GoalServer("move_base")
        self.outputs = NavOutputs(self.costmap, self.server, values)
        self.faults = NavFaults(nav_fault_config(values), np.random.default_rng(values["fault_seed"]),
                                exited_before=bool(rospy.get_param("~fault_exited", False)))
        self.exit_code = 0
        self._serving = self._held_back = False
        self._start_server(rospy.Time.now())
        self.guard = CycleGuard("navigator", rospy.logerr, on_error=lambda: self.outputs.command(0.0, 0.0),
                                ending=rospy.is_shutdown)
        self.injected_errors = InjectedErrors(values["fault_error_every"])
        self.timer = rospy.Timer(rospy.Duration(1.0 / values["controller_frequency"]),
                                 lambda event: self.guard.run(self._cycle, event))
        self.heartbeat.start()

    def _subscribe(self, values: dict) -> None:
        """The map, the keepout grid, the scan (each stores the latest) and move_base_simple/goal."""
        self._lock = threading.Lock()
        self._map: Optional[OccupancyGrid] = None
        self._keepout: Optional[OccupancyGrid] = None
        self._scan: Optional[LaserScan] = None
        self._pending_simple: Optional[PoseStamped] = None
        self.watched_subscribers = WatchedSubscribers([
            WatchedSubscriber(values["map_topic"], OccupancyGrid, store_latest(self, self._lock, "_map"),
                              queue_size=1),
            WatchedSubscriber(values["keepout_topic"], OccupancyGrid, store_latest(self, self._lock, "_keepout"),
                              queue_size=1),
            WatchedSubscriber("scan", LaserScan, store_latest(self, self._lock, "_scan"), queue_size=1)])
        rospy.Subscriber("move_base_simple/goal", PoseStamped, self._on_simple_goal, queue_size=1)

    def _start_server(self, now: rospy.Time) -> None:
        if self._serving:
            return
        if not self.faults.server_may_start(now.to_sec()):
            self._held_back = self._held_back or not now.is_zero()  # zero: no /clock yet, nothing held back
            return
        if self._held_back:
            rospy.logwarn(f"navigator: injected fault: the move_base action server starts only now, "
                          f"at {now.to_sec():.1f} s")
        self.server.start()
        self._serving = True

    def _inject_faults(self, now: rospy.Time) -> bool:
        """Apply the injected start delay and exit due at ``now``; False when the node is to die. (An injected
        abort is applied in :meth:`_cycle`, after the cycle's goal requests.)"""
        t = now.to_sec()
        self._start_server(now)
        if self.faults.exit_due(t):
            rospy.set_param("~fault_exited", True)
            rospy.logerr(f"navigator: injected fault: exiting at {t:.1f} s")
            self.outputs.command(0.0, 0.0)
            self.exit_code = 1
            rospy.signal_shutdown("injected fault")
            return False
        return True

    # ----------------------------------------------------------------- callbacks: store only

    def _on_simple_goal(self, msg: PoseStamped) -> None:
        with self._lock:
            self._pending_simple = msg

    # ----------------------------------------------------------------- the control cycle

    def _cycle(self, event: rospy.timer.TimerEvent) -> None:
        now = rospy.Time.now()
        if not self._inject_faults(now):
            return
        try:
            self._control(now)
        finally:  # last, once the cycle's command is out: a synced sim does not run on while it is made
            self.heartbeat.beat(now)

    def _control(self, now: rospy.Time) -> None:
        """One control cycle at sim time ``now``: goal requests, the scan, the plan and the command."""
        self.injected_errors.check(now.to_sec())
        self.watched_subscribers.check()
        scan, simple = self._take_latest()
        self.guard.working_on = "the goal"
        pose, why = lookup_pose2(self.tf, self.p["global_frame"], self.p["robot_base_frame"])
        self._take_goals(now, simple)
        if self._active and self.faults.abort_due(now.to_sec()):  # after the requests: a cancelled goal is spared
            self.core.cancel()
            self._finish(Status.ABORTED, "injected fault: goal aborted on purpose")
        self.guard.working_on = f"the scan on {rospy.resolve_name('scan')}"
        points, clearance, scan_ok = self.intake.use(scan, now, pose)
        self.guard.working_on = "following the plan"
        if self._active and pose is None:
            rospy.logwarn_throttle(5.0, f"navigator: waiting for the robot's pose: {why}")
        self._drive(now, pose, self.core.update(now.to_sec(), pose, points, clearance), scan_ok)
        self.outputs.costmap_if_due(now)

    def _take_latest(self) -> Tuple[Optional[LaserScan], Optional[PoseStamped]]:
        """The latest scan and simple goal; a new map or keepout grid goes into the costmap on the way."""
        with self._lock:
            map_msg, self._map = self._map, None
            keepout_msg, self._keepout = self._keepout, None
            scan = self._scan
            simple, self._pending_simple = self._pending_simple, None
        if map_msg is not None and self._usable_grid(map_msg, self.p["map_topic"]):
            self.guard.working_on = f"the map on {rospy.resolve_name(self.p['map_topic'])}"
            self.costmap.set_static(grid_data(map_msg), geometry_of(map_msg))
        if keepout_msg is not None and self._usable_grid(keepout_msg, self.p["keepout_topic"]):
            self.guard.working_on = f"the keepout grid on {rospy.resolve_name(self.p['keepout_topic'])}"
            self.costmap.set_keepout(grid_data(keepout_msg), geometry_of(keepout_msg))
        return scan, simple

    def _take_goals(self, now: rospy.Time, simple: Optional[PoseStamped]) -> None:
        """A new simple goal (preempting the action's), a new action goal, a cancel request."""
        pending = self.server.take_new_goal()
        if simple is not None:
            self.server.set_preempted(self._goal_id, MoveBaseResult(), "replaced by a goal on move_base_simple/goal")
            self._start_goal(simple, now, None)
        if pending is not None:
            self._start_goal(pending[1], now, pending[0])
        if self._active and self.server.cancel_requested(self._goal_id):
            self.core.cancel(now.to_sec())
            self._finish(Status.IDLE, "preempted")

    def _drive(self, now: rospy.Time, pose: Optional[Pose2], out: Output, scan_ok: bool) -> None:
        """The core's command out (a stop without a fresh scan), the plan, feedback, and the goal's end."""
        if self._active and not scan_ok:
            out.v, out.w = 0.0, 0.0
            rospy.logwarn_throttle(5.0, f"navigator: no scan newer than {self.p['scan_timeout']} s on "
                                        f"{rospy.resolve_name('scan')}: stopped (never driving blind)")
        if not self._active:
            return
        self.outputs.command(out.v, out.w)
        if out.new_plan and self.core.goal is not None:
            self.outputs.plan(self.core.goal.plan, now)
        if pose is not None:
            self.outputs.feedback(self._goal_id, pose, now)
        if out.status in (Status.SUCCEEDED, Status.ABORTED):
            self._finish(out.status, out.message)

    @staticmethod
    def _usable_grid(msg: OccupancyGrid, topic: str) -> bool:
        problem = occupancy_grid_problem(msg)
        if problem is not None:
            rospy.logerr_throttle(10.0, f"navigator: {rospy.resolve_name(topic)}: grid ignored: {problem}")
        return problem is None

    def _start_goal(self, target: PoseStamped, now: rospy.Time, goal_id: Optional[str]) -> None:
        self._goal_id = goal_id
        problem = pose_problem(target.pose)
        if problem is not None:
            self._active = True
            self._finish(Status.ABORTED, f"goal refused: {problem}")
            return
        frame = target.header.frame_id or self.p["global_frame"]
        goal = pose2_of(target.pose)
        if frame != self.p["global_frame"]:
            frame_pose, why = lookup_pose2(self.tf, self.p["global_frame"], frame, None, 0.5)
            if frame_pose is None:
                self._active = True
                self._finish(Status.ABORTED, f"cannot use a goal in frame {frame}: {why}")
                return
            goal = compose(frame_pose, goal)
        self.core.set_goal(goal[0], goal[1], goal[2], now.to_sec())
        self._active = True
        robot, _ = lookup_pose2(self.tf, self.p["global_frame"], self.p["robot_base_frame"])
        self.faults.goal_accepted(now.to_sec(), math.hypot(goal[0] - robot[0], goal[1] - robot[1])
                                  if robot is not None else math.inf)
        rospy.loginfo(f"navigator: new goal ({goal[0]:.2f}, {goal[1]:.2f}, {goal[2]:.2f}) in {self.p['global_frame']}")

    def _finish(self, status: Status, message: str) -> None:
        self.outputs.command(0.0, 0.0)
        self._active = False
        self.faults.goal_ended()
        if status == Status.ABORTED:
            rospy.logwarn(f"navigator: goal aborted: {message}")
        if not self.server.is_active(self._goal_id):
            return
        if status == Status.SUCCEEDED:
            self.server.set_succeeded(self._goal_id, MoveBaseResult(), message)
        elif status == Status.ABORTED:
            self.server.set_aborted(self._goal_id, MoveBaseResult(), message)
        else:
            self.server.set_preempted(self._goal_id, MoveBaseResult(), message)


def main() -> None:
    rospy.init_node("navigator")
    try:
        values = read_params(NAV_PARAMS, rospy.get_param, source=rospy.get_name(),
                             present=private_names(), extra=("fault_exited",))
    except ParamError as err:
        rospy.logfatal(f"navigator: {err}")
        sys.exit(1)
    gridgeom.warm_up()  # numba's raytrace and path cost kernels now, not at the first scan and plan
    gridgraph.warm_up()
    node = NavigatorNode(values)
    rospy.loginfo(f"navigator: serving move_base; planning on {values['map_topic']}, keepout from "
                  f"{values['keepout_topic']}, frames {values['global_frame']} -> {values['robot_base_frame']}")
    rospy.spin()
    sys.exit(node.exit_code)
