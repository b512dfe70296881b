"""Goal handling with move_base's semantics, over the costmap, planner, controller and safety check.

One goal at a time. Each control cycle :meth:`Navigator.update` takes the robot's pose (m,
rad, global frame) and the obstacle and tile points around it (base_footprint frame), and
returns a velocity command and the goal's status. The goal SUCCEEDS within the xy and yaw
tolerances; it is ABORTED when no plan can be found for ``planner_patience`` seconds, or
when the robot has made no progress for ``progress_timeout`` seconds, after the recovery
behaviours (clear the laser marks and rotate in place; back off) have been tried, as
move_base does: the first starts after half the timeout, each is followed by a quarter
timeout of path following. Backing off is the short drive, forward or back, straight or on an
arc, that best frees the body to turn (navigation/escape.py); where turning on the spot is not
possible it comes first, and a robot at its goal that cannot turn to the goal's heading drives on
to the goal point itself (when it lies ahead), then tries a backoff before giving the goal up.
Where the turn the path or the goal's heading asks for is blocked on the spot (beside a wall's end),
or the way ahead is blocked with the path off to one side (a nose under a box's corner at a gap's
mouth), the robot turns the same way on a tight arc, back or forward, before any recovery is due.
A logger (any callable taking a string) is handed in by the ROS layer.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Callable, List, Optional, Tuple

import numpy as np

from minitask5.common.geometry import Pose, wrap_angle
from minitask5.navigation.controller import (ControllerConfig, closest_index, follow, follow_reverse,
                                             path_heading_error, turn_to)
from minitask5.navigation.costmap import Costmap
from minitask5.navigation.escape import EscapeConfig, EscapeMove
from minitask5.navigation.outcome import Output, Status
from minitask5.navigation.recovery import Recovery
from minitask5.navigation.planner import Plan, PlannerConfig, cell_prices, path_length, plan_path, polyline_cost
from minitask5.navigation.safety import SafetyConfig, is_safe, safe_command

__all__ = ["Navigator", "NavigatorConfig", "Output", "Status"]

RESEND_WINDOW = 5.0  # s: a goal sent again this soon after its cancel continues where it stopped
RESEND_TOLERANCE = 0.3  # m: and this near the cancelled one
CLOSE_IN_TOLERANCE = 0.05  # m: a robot at its goal that cannot turn there drives on to this near the goal point
CLOSE_IN_MIN_DISTANCE = CLOSE_IN_TOLERANCE + 0.02  # m: nearer the goal point than this, driving on gains nothing
CLOSE_IN_TIME = 6.0  # s it may take for that before it turns (or backs off) where it is
ARC_TURN_SPEED = 0.06  # m/s of a turn on an arc where the turn on the spot is blocked (the crawl's speed)
ARC_TURN_RADII = (0.15, 0.3, 0.5)  # m: the arcs tried, tightest first, each back first, then forward


@dataclass(frozen=True)
class NavigatorConfig:
    """Tolerances (m, rad), rates (Hz) and patience (s) of the goal logic."""

    xy_goal_tolerance: float = 0.25
    yaw_goal_tolerance: float = 0.17
    planner_frequency: float = 1.0  # Hz: re-plan this often while following
    planner_patience: float = 5.0  # s without a plan before recovery, then abort
    progress_timeout: float = 15.0  # s without progress before abort (recovery at half of it)
    trap_time: float = 120.0  # s a spot where a goal was given up for no progress stays closed to plans (0: never)
    progress_distance: float = 0.1  # m the remaining path must shrink by to count as progress
    recovery_rotate_timeout: float = 8.0  # s
    escape: EscapeConfig = field(default_factory=EscapeConfig)  # the back-off drive
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    planner: PlannerConfig = field(default_factory=PlannerConfig)
    safety: SafetyConfig = field(default_factory=SafetyConfig)


@dataclass
class _Goal:
    x: float
    y: float
    yaw: float
    started: float
    plan: Optional[np.ndarray] = None
    planned_at: float = -math.inf
    path_index: int = 0
    no_plan_since: Optional[float] = None
    best_remaining: float = math.inf
    progress_at: float = 0.0
    recoveries_done: List[str] = field(default_factory=list)
    recovery: Optional[str] = None
    recovery_started: float = 0.0
    recovery_start_pose: Optional[Pose] = None
    recovery_turned: float = 0.0
    escape: Optional[EscapeMove] = None  # the back-off drive under way
    escape_steps: int = 0  # back-off drives made in this recovery
    last_yaw: Optional[float] = None
    goal_used: Optional[Tuple[float, float]] = None
    turning_since: Optional[float] = None
    best_yaw_error: float = math.inf
    yaw_progress_at: float = 0.0
    turn_sign: float = 0.0  # +1/-1: turning to the goal heading the long way round (the short way is blocked)
    flip_error: float = 0.0  # rad: the heading error when the long way round was chosen (0: not chosen)
    reversing: bool = False  # has backed along the path (logged once per goal)
    closing_until: Optional[float] = None  # s: driving on to the goal point (its turn was blocked) until then
    closed_in: bool = False  # has driven on to the goal point once (tried once per goal)
    kept: bool = False  # the plan was kept through narrowed cells at the latest re-plan (see Navigator._replan)
    kept_once: bool = False  # a plan was kept so at some re-plan (logged once per goal)


class Navigator:
    """Drives to one goal at a time over a :class:`Costmap`."""

    def __init__(self, costmap: Costmap, config: NavigatorConfig = NavigatorConfig(),
                 log: Callable[[str], None] = lambda text: None):
        self.costmap = costmap
        self.config = config
        self.log = log
        self.goal: Optional[_Goal] = None
        self.last_plan: Optional[Plan] = None
        self._cancelled: Optional[Tuple[_Goal, float]] = None  # the goal last cancelled, and when (s)
        self.recovery = Recovery(costmap, config, log)  # navigation/recovery.py

    def set_goal(self, x: float, y: float, yaw: float, now: float) -> None:
        """Start driving to (x, y, yaw) in the costmap frame; replaces any current goal.

        The same goal sent again soon after a cancel (a client that interrupts and resends it, as the explorer's
        obstacle avoidance does) goes on where it stopped: its stall clock and the recoveries already tried
        carry over, so that a robot wedged on the way escalates to backing off and to an abort instead of
        rotating again at each resend."""
        self.goal = _continued(_Goal(x, y, yaw, started=now, progress_at=now), self._cancelled, now)
        self._cancelled = None

    def cancel(self, now: float = math.nan) -> None:
        """Drop the goal (``now``, s: when; a resend of it soon after continues it)."""
        if self.goal is not None and math.isfinite(now):
            self._cancelled = (self.goal, now)
        self.goal = None

    # ----------------------------------------------------------------- the cycle

    def update(self, now: float, pose: Optional[Pose], points: np.ndarray, clearance: float) -> Output:
        """One control cycle. ``points`` (N, 2): obstacles and tile cells in base_footprint (m)."""
        self.costmap.expire_traps(now)
        if pose is not None:
            self.costmap.add_driven(pose[0], pose[1])  # driven under any command: ours or another node's
        goal = self.goal
        if goal is None:
            return Output(0.0, 0.0, Status.IDLE)
        if pose is None:
            return Output(0.0, 0.0, Status.ACTIVE, "waiting for the robot's pose")
        if goal.recovery is not None:
            return self.recovery.step(goal, now, pose, points)
        distance = math.hypot(goal.x - pose[0], goal.y - pose[1])
        if goal.closing_until is not None and (distance <= CLOSE_IN_TOLERANCE or now > goal.closing_until):
            goal.closing_until, goal.yaw_progress_at = None, now  # there, or out of time: turn from here
        tolerance = CLOSE_IN_TOLERANCE if goal.closing_until is not None else self.config.xy_goal_tolerance
        if distance <= tolerance:
            return self._at_goal(goal, now, pose, points, distance)
        return self._follow_plan(goal, now, pose, points, clearance)

    def _at_goal(self, goal: "_Goal", now: float, pose: Pose, points: np.ndarray, distance: float) -> Output:
        """Within the goal's position tolerance (``distance`` m from the goal point): turn to its heading; where
        the turn is blocked both ways, drive on to the goal point first (the client chose it where the body has
        room; xy_goal_tolerance short of it, it may not have), else turn on arcs, then make room by a backoff
        once; abort when the turn stays blocked or does not settle."""
        cfg = self.config
        error = abs(wrap_angle(goal.yaw - pose[2]))
        if error <= cfg.yaw_goal_tolerance:
            self.goal = None
            return Output(0.0, 0.0, Status.SUCCEEDED, "goal reached")
        if goal.turning_since is None or error < goal.best_yaw_error - 0.1:
            goal.turning_since = goal.turning_since if goal.turning_since is not None else now
            goal.best_yaw_error, goal.yaw_progress_at = min(error, goal.best_yaw_error), now
        if now - goal.yaw_progress_at > cfg.progress_timeout / 4.0 and "backoff" not in goal.recoveries_done:
            self.recovery.start(goal, now, pose, ("backoff",), points, goal.yaw_progress_at)  # room to turn
            return self.recovery.step(goal, now, pose, points)
        if now - goal.yaw_progress_at > cfg.progress_timeout / 2.0:
            return self._abort(f"at the goal but cannot turn to its heading (blocked for "
                               f"{now - goal.yaw_progress_at:.0f} s)")
        if now - goal.turning_since > 2.0 * cfg.progress_timeout:
            return self._abort(f"at the goal but did not settle on its heading in {now - goal.turning_since:.0f} s")
        out = self._turn_to_heading(goal, now, pose[2], points)
        if out.v != 0.0 or out.w != 0.0:
            return out
        if not goal.closed_in and distance > CLOSE_IN_MIN_DISTANCE:
            goal.closed_in = True  # once: a goal point behind or beside would need the turn it cannot make
            bearing = wrap_angle(math.atan2(goal.y - pose[1], goal.x - pose[0]) - pose[2])
            if abs(bearing) < cfg.controller.rotate_in_place_angle:
                goal.closing_until, goal.progress_at = now + CLOSE_IN_TIME, now
                self.log("navigator: no room to turn to the goal heading here; driving on to the goal point")
                return out
        return self._arc_turn(points, wrap_angle(goal.yaw - pose[2])) or out

    def _follow_plan(self, goal: "_Goal", now: float, pose: Pose, points: np.ndarray, clearance: float) -> Output:
        """On the way: plan when due, watch progress (recoveries, then an abort that closes the spot to plans
        for a while), and follow the plan under the safety check."""
        cfg = self.config
        x, y = pose[0], pose[1]
        new_plan = False
        if goal.plan is None or now - goal.planned_at >= 1.0 / cfg.planner_frequency or self._blocked(goal):
            new_plan = self._replan(goal, now, pose)
        if goal.plan is None:
            return self._no_plan(goal, now)
        goal.path_index = closest_index(goal.plan, x, y, goal.path_index)
        remaining = math.hypot(goal.plan[goal.path_index, 0] - x, goal.plan[goal.path_index, 1] - y) + \
            path_length(goal.plan[goal.path_index:])
        if remaining < goal.best_remaining - cfg.progress_distance:
            goal.best_remaining, goal.progress_at = remaining, now
        stalled = now - goal.progress_at
        if stalled > cfg.progress_timeout:
            if cfg.trap_time > 0.0:  # wedged (a band too narrow to turn in): plan round this spot for a while
                self.costmap.add_trap(x, y, now + cfg.trap_time)
                self.log(f"navigator: ({x:.2f}, {y:.2f}) closed to plans for {cfg.trap_time:.0f} s")
            return self._abort(f"no progress for {stalled:.0f} s (after recovery: "
                               f"{', '.join(goal.recoveries_done) or 'none possible'})")
        if stalled > cfg.progress_timeout / 2.0:
            order = ("rotate", "backoff") if is_safe(points, 0.0, 1.0, cfg.safety) else ("backoff", "rotate")
            if self.recovery.start(goal, now, pose, order, points, goal.progress_at):
                return self.recovery.step(goal, now, pose, points)
        v, w = follow(goal.plan, pose, goal.path_index, clearance, remaining, cfg.controller)
        turn = path_heading_error(goal.plan, pose, goal.path_index, cfg.controller) if v == 0.0 else 0.0
        if v == 0.0 and w != 0.0 and not self._turn_clear(points, w, turn):
            out = self._back_along(goal, pose, points) or self._arc_turn(points, w) or \
                self._guarded(points, v, w)
        else:
            out = self._guarded(points, v, w)
            if out.v == 0.0 and out.w == 0.0 and v > 0.0:  # a nose at an edge beside the way: turn toward it
                out = self._arc_turn(points, path_heading_error(goal.plan, pose, goal.path_index, cfg.controller)) \
                    or out
        out.new_plan = new_plan
        return out

    def _turn_clear(self, points: np.ndarray, w: float, angle: float) -> bool:
        """Whether turning on the spot at ``w`` rad/s through ``angle`` rad keeps the body off every point."""
        duration = abs(angle) / max(abs(w), 1e-3)
        return is_safe(points, 0.0, w, replace(self.config.safety, horizon=max(duration, self.config.safety.step)))

    def _arc_turn(self, points: np.ndarray, w: float) -> Optional[Output]:
        """Turn the way of ``w`` (rad/s; its sign only) on an arc, back or forward (a body wedged there came
        in forward), the tightest safe one first; else (or for ``w`` 0: no way to turn) None. For a turn on the
        spot (toward the path, or to the goal's heading) that is blocked (beside a wall's end, the rear corners
        swing into it) and for a way ahead that is blocked while the path lies to one side. Each arc turns the
        heading the same way, so arcs back and forward as the check allows make a k-point turn (a wedge beside a
        jamb's end that recoveries did not undo cost a mission 60 s)."""
        if w == 0.0:
            return None
        for radius in ARC_TURN_RADII:
            arc_w = math.copysign(ARC_TURN_SPEED / radius, w)
            for arc_v in (-ARC_TURN_SPEED, ARC_TURN_SPEED):
                if is_safe(points, arc_v, arc_w, self.config.safety):
                    return Output(arc_v, arc_w, Status.ACTIVE,
                                  "turning on an arc: no room to turn on the spot or drive on")
        return None

    def _back_along(self, goal: _Goal, pose: Pose, points: np.ndarray) -> Optional[Output]:
        """Back along the path when it lies behind and turning round is blocked (a narrow passage)."""
        assert goal.plan is not None
        command = follow_reverse(goal.plan, pose, goal.path_index, self.config.controller)
        if command is None:
            return None
        out = self._guarded(points, *command)
        if out.v >= 0.0:
            return None
        if not goal.reversing:
            goal.reversing = True
            self.log("navigator: no room to turn round; reversing along the path")
        out.message = "reversing along the path: no room to turn"
        return out

    def _turn_to_heading(self, goal: _Goal, now: float, yaw: float, points: np.ndarray) -> Output:
        """Turn on the spot to the goal's heading: the short way, or the long way round when the short
        way is blocked and the long one is not (kept once chosen, so it does not dither)."""
        v, w = turn_to(yaw, goal.yaw, self.config.controller)
        error = abs(wrap_angle(goal.yaw - yaw))
        if goal.turn_sign and error < goal.flip_error - 0.1:
            goal.turn_sign = 0.0  # round to the other side: the short way is now the way it was turning
        if goal.turn_sign:
            w = goal.turn_sign * max(abs(w), 0.5)
        out = self._guarded(points, v, w)
        if out.limited and not goal.flip_error:  # the long way round is tried once per goal
            other_w = -math.copysign(max(abs(w), 0.5), w)
            other = self._guarded(points, 0.0, other_w)
            # only a way round that is clear all the way: one blocked half way leaves the body turned to and fro
            if not other.limited and self._turn_clear(points, other_w, 2.0 * math.pi - error):
                goal.turn_sign, goal.flip_error = -math.copysign(1.0, w), error
                goal.yaw_progress_at = now + 2.0 * math.pi / max(abs(other.w), 1e-3)  # time for the way round
                self.log("navigator: the short turn to the goal heading is blocked; turning the other way")
                return other
        return out

    # ----------------------------------------------------------------- planning

    def _replan(self, goal: _Goal, now: float, pose: Pose) -> bool:
        """Plan again; True when a new plan was taken. The current plan is kept instead where only narrowed cells
        (:meth:`Costmap.narrowed`) close it and it costs less than the new one with them at the dearest passable
        price: where laser noise opens and closes a passage as wide as the robot needs from scan to scan, a plan
        through it and one round it took turns, and the robot turned to and fro between them and got nowhere.
        Near the passage the planner opens it itself (its escape radius); the safety check on the scan's points
        decides whether the body passes."""
        goal.planned_at = now
        if self.costmap.geometry is None:
            self.last_plan = Plan(None, math.inf, "no map received yet")
            goal.plan = None
            return False
        plan = plan_path(self.costmap.costs(), self.costmap.geometry, pose[:2], (goal.x, goal.y),
                         self.config.planner)
        if plan.path is None and self.costmap.traps:  # the only way goes through a trapped spot: take it
            plan = plan_path(self.costmap.costs(traps=False), self.costmap.geometry, pose[:2], (goal.x, goal.y),
                             self.config.planner)
        kept_cost = self._narrowed_cost(goal, pose)
        if kept_cost < plan.cost:
            if not goal.kept_once:
                self.log("navigator: the way ahead narrowed; keeping to it (the way round costs more)")
            goal.kept = goal.kept_once = True
            self.last_plan = Plan(goal.plan, kept_cost, "kept through narrowed cells", goal.goal_used)
            return False
        goal.kept = False
        self.last_plan = plan
        if plan.path is None:
            goal.plan = None
            return False
        goal.plan, goal.path_index, goal.no_plan_since, goal.goal_used = plan.path, 0, None, plan.goal_used
        return True

    def _remaining_cells(self, goal: _Goal) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(points, rows, cols) of the current plan from the point after the robot's, clipped to the grid."""
        assert goal.plan is not None and self.costmap.geometry is not None
        geometry = self.costmap.geometry
        ahead = goal.plan[goal.path_index + 1:]
        rows, cols = geometry.cells_of(ahead)
        inside = geometry.inside(rows, cols)
        return ahead[inside], rows[inside], cols[inside]

    def _narrowed_cost(self, goal: _Goal, pose: Pose) -> float:
        """The cost (planner units) of the rest of the current plan when narrowed cells close it and nothing
        else does (narrowed cells at the dearest passable price, as an inflated cell of cost 252), else inf."""
        if goal.plan is None or self.costmap.geometry is None:
            return math.inf
        ahead, rows, cols = self._remaining_cells(goal)
        if ahead.size == 0:
            return math.inf
        hard, narrow = self.costmap.narrowed(rows, cols)
        if hard.any() or not narrow.any():
            return math.inf
        config = self.config.planner
        price = cell_prices(self.costmap.costs()[rows, cols], config)
        price[narrow] = 1.0 + config.cost_weight
        return polyline_cost(np.vstack([np.asarray(pose[:2], dtype=float), ahead]), np.concatenate([price[:1], price]))

    def _blocked(self, goal: _Goal) -> bool:
        """Whether the current plan now crosses a closed cell (a new obstacle or tile; a trap is no block; the
        narrowed cells a re-plan kept it through, neither)."""
        if goal.plan is None or self.costmap.geometry is None:
            return False
        _, rows, cols = self._remaining_cells(goal)
        closed = self.costmap.closed_at(rows, cols)
        if goal.kept:
            closed &= self.costmap.narrowed(rows, cols)[0]
        return bool(np.any(closed))

    def _no_plan(self, goal: _Goal, now: float) -> Output:
        reason = self.last_plan.reason if self.last_plan else "no plan"
        if goal.no_plan_since is None:
            goal.no_plan_since = now
            self.log(f"navigator: cannot plan to ({goal.x:.2f}, {goal.y:.2f}): {reason}")
        waited = now - goal.no_plan_since
        if waited >= self.config.planner_patience:
            if "clear" not in goal.recoveries_done:
                goal.recoveries_done.append("clear")
                self.costmap.clear_obstacles()
                goal.no_plan_since = now
                self.log("navigator: no plan; clearing the laser marks and trying again")
            else:
                return self._abort(f"no valid plan for {waited:.0f} s: {reason}")
        return Output(0.0, 0.0, Status.ACTIVE, reason)

    def _abort(self, message: str) -> Output:
        self.goal = None
        return Output(0.0, 0.0, Status.ABORTED, message)

    # ----------------------------------------------------------------- safety

    def _guarded(self, points: np.ndarray, v: float, w: float) -> Output:
        safe_v, safe_w, limited = safe_command(points, v, w, self.config.safety)
        return Output(safe_v, safe_w, Status.ACTIVE, "slowed or stopped by the safety check" if limited else "",
                      limited=limited)


def _continued(goal: _Goal, cancelled: Optional[Tuple[_Goal, float]], now: float) -> _Goal:
    """``goal`` (new at ``now``, s), with the stall clock and recoveries of the goal ``cancelled`` (with when)
    if that is the same goal sent again within ``RESEND_WINDOW``."""
    if cancelled is not None and now - cancelled[1] <= RESEND_WINDOW and \
            math.hypot(cancelled[0].x - goal.x, cancelled[0].y - goal.y) <= RESEND_TOLERANCE:
        goal.progress_at, goal.best_remaining = cancelled[0].progress_at, cancelled[0].best_remaining
        goal.recoveries_done = list(cancelled[0].recoveries_done)
    return goal
