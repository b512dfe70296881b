"""move_base's recovery behaviours for the navigator core: clear the laser marks and rotate in place, and
back off (the short drives of navigation/escape.py that best free the body to turn, up to
``MAX_ESCAPE_STEPS`` in a row). The state of the recovery under way lives on the goal
(navigation/navigator.py ``_Goal``). Poses in m and rad in the global frame, points in base_footprint.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING, Callable, Optional, Tuple

import numpy as np

from minitask5.common.geometry import Pose, wrap_angle
from minitask5.navigation.costmap import Costmap
from minitask5.navigation.outcome import Output, Status
from minitask5.navigation.escape import best_escape, drive_poses, turn_room
from minitask5.navigation.safety import footprint_hits, is_safe

if TYPE_CHECKING:
    from minitask5.navigation.navigator import NavigatorConfig, _Goal

MAX_ESCAPE_STEPS = 4  # back-off drives in one recovery, each chosen from where the last one ended


class Recovery:
    """Starts and steps the recoveries of the navigator's goals."""

    def __init__(self, costmap: Costmap, config: "NavigatorConfig", log: Callable[[str], None]):
        self.costmap = costmap
        self.config = config
        self.log = log

    def start(self, goal: "_Goal", now: float, pose: Pose, order: Tuple[str, ...],
              points: np.ndarray, progress_at: float) -> bool:
        """Start the first recovery of ``order`` ("rotate", "backoff") not yet tried for ``goal``; whether one
        started. ``progress_at`` (s): when the goal last made progress, for the log."""
        for name in order:
            if name not in goal.recoveries_done:
                goal.recoveries_done.append(name)
                goal.recovery, goal.recovery_started = name, now
                goal.recovery_start_pose, goal.recovery_turned, goal.last_yaw = pose, 0.0, pose[2]
                if name == "rotate":
                    self.costmap.clear_obstacles(np.array(pose[:2]), keep_radius=1.0)
                else:
                    goal.escape, goal.escape_steps = best_escape(points, self.config.escape), 0
                self.log(f"navigator: no progress for {now - progress_at:.0f} s; recovery: {name}")
                return True
        return False

    def step(self, goal: "_Goal", now: float, pose: Pose, points: np.ndarray) -> Output:
        """The command of the recovery under way; when it is over, a stop and a fresh plan to follow."""
        cfg = self.config
        assert goal.recovery_start_pose is not None and goal.last_yaw is not None
        elapsed = now - goal.recovery_started
        if goal.recovery == "rotate":
            goal.recovery_turned += abs(wrap_angle(pose[2] - goal.last_yaw))
            goal.last_yaw = pose[2]
            if goal.recovery_turned < 2.0 * math.pi and elapsed < cfg.recovery_rotate_timeout:
                if is_safe(points, 0.0, 1.0, cfg.safety):
                    return Output(0.0, 1.0, Status.ACTIVE, "recovery: rotating")
        elif goal.escape is not None:
            out = self._escape_step(goal, now, pose, points)
            if out is not None:
                return out
            goal.yaw_progress_at = max(goal.yaw_progress_at, now)  # a new chance to turn to the goal's heading
        goal.recovery, goal.escape = None, None
        goal.plan = None  # plan afresh after a recovery
        # the recovery's own time does not count: follow the new plan a quarter timeout before the next
        goal.progress_at = max(goal.progress_at, now - cfg.progress_timeout / 4.0)
        return Output(0.0, 0.0, Status.ACTIVE, "recovery done")

    def _escape_step(self, goal: "_Goal", now: float, pose: Pose, points: np.ndarray) -> Optional[Output]:
        """The command of the back-off drive under way; when it is done (or blocked), the next drive
        of at most ``MAX_ESCAPE_STEPS`` while turning is still not possible; None when finished."""
        move = goal.escape
        assert move is not None and goal.recovery_start_pose is not None
        rest = self._escape_rest(goal, pose, now)
        if rest > 0.0 and not footprint_hits(points, drive_poses(move.v, move.w, rest, 4), self.config.escape.margin):
            what = "turning" if move.v == 0.0 else "backing off" if move.v < 0 else "creeping forward"
            return Output(move.v, move.w, Status.ACTIVE, f"recovery: {what}")
        goal.escape_steps += 1
        here = float(turn_room(points, np.zeros((1, 3)))[0]) if len(points) else math.inf
        following = best_escape(points, self.config.escape) if here < 0.0 else None
        if following is None or goal.escape_steps >= MAX_ESCAPE_STEPS:
            return None
        goal.escape, goal.recovery_start_pose, goal.recovery_started = following, pose, now
        return self._escape_step(goal, now, pose, points)

    @staticmethod
    def _escape_rest(goal: "_Goal", pose: Pose, now: float) -> float:
        """Seconds of the back-off drive still to go, from how far the robot has got (0: done or overdue)."""
        move, start = goal.escape, goal.recovery_start_pose
        assert move is not None and start is not None
        if now - goal.recovery_started > 2.0 * move.duration:
            return 0.0
        if move.v != 0.0:
            done = math.hypot(pose[0] - start[0], pose[1] - start[1]) / (abs(move.v) * move.duration)
        else:
            done = abs(wrap_angle(pose[2] - start[2])) / (abs(move.w) * move.duration)
        return max(0.0, (1.0 - done) * move.duration)
