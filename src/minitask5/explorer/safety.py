"""The explorer's motion safety: whether a direct drive (obstacle and tile avoidance, approaches, ways out)
keeps the body off everything the laser sees and off every tile, and the ways out of tight spots.

:class:`MotionSafety` reads the model's laser points, tiles and driven path; the mission passes every direct
command through :meth:`MotionSafety.safe_drive` after the arbiter. Poses (x, y, yaw) in the global frame (m,
rad), speeds in m/s and rad/s.
"""
from __future__ import annotations

import math
from dataclasses import replace
from typing import TYPE_CHECKING, Optional, Tuple

import numpy as np

from minitask5.common.geometry import Pose
from minitask5.navigation.escape import TURN_RADIUS, EscapeConfig, best_escape
from minitask5.navigation.safety import SafetyConfig, arc_poses, is_safe, safe_command

if TYPE_CHECKING:
    from minitask5.explorer.model import WorldModel

ESCAPE_SPEED = 0.05  # m/s backing along the path, out of a spot where the body can neither turn nor back straight
ESCAPE_TURN = 0.6  # rad/s at most while backing along the path
RETRACE_DISTANCE = 0.35  # m back along the driven path that the way out heads for


class MotionSafety:
    """Safety checks and ways out for direct drives, over a :class:`WorldModel`."""

    def __init__(self, model: "WorldModel"):
        self.model = model
        self._flipped_turn = 0.0  # sign of a requested turn that safe_drive is turning the other way

    def turn_room(self, pose: Pose, angle: float = math.pi / 2, w: float = 0.8,
                  config: SafetyConfig = SafetyConfig()) -> Tuple[bool, bool]:
        """Whether the body can turn on the spot by ``angle`` rad to the left, and to the right, without
        touching anything the laser sees or a tile."""
        points = self.model.nearby_points(pose)
        sweep = replace(config, horizon=angle / w)
        return is_safe(points, 0.0, w, sweep), is_safe(points, 0.0, -w, sweep)

    def drive_ok(self, pose: Pose, v: float, w: float, config: SafetyConfig = SafetyConfig()) -> bool:
        """Whether (v, w) held for the safety horizon is one ``safe_drive`` would let through unchanged."""
        if v != 0.0 and self._boxed_in_by_tiles(pose, v, w, config):
            return False
        return is_safe(self.model.nearby_points(pose), v, w, config)

    def escape_command(self, pose: Pose, config: SafetyConfig = SafetyConfig()) -> Optional[Tuple[float, float]]:
        """A way out for a robot that can neither turn on the spot nor back straight off: back along the
        way it came (its body was there a moment ago), else the short drive that best frees the body to
        turn (navigation.escape, as the navigator's recovery), else a quarter turn on the spot. All are
        checked with the escape's margin, smaller than the safety check's: a robot already nearer than that
        to a wall must still get out. None when every way is blocked."""
        points = self.model.nearby_points(pose)
        back = self._retrace(pose)
        if back is not None and is_safe(points, *back, self._escape_safety(config)):
            return back
        move = best_escape(points)
        if move is not None:
            return move.v, move.w
        # room to turn with the escape's margin, not the safety check's: turn (things 0.26-0.29 m off)
        for w in (ESCAPE_TURN, -ESCAPE_TURN):
            if is_safe(points, 0.0, w, replace(self._escape_safety(config), horizon=math.pi / 2 / ESCAPE_TURN)):
                return 0.0, w
        return None

    @staticmethod
    def _escape_safety(config: SafetyConfig) -> SafetyConfig:
        return replace(config, margin=min(config.margin, EscapeConfig.margin))

    def _retrace(self, pose: Pose, distance: float = RETRACE_DISTANCE) -> Optional[Tuple[float, float]]:
        """Reverse pure pursuit toward the point ``distance`` m back along the driven path (None: no such
        point behind the robot)."""
        walked, target = 0.0, None
        for (x0, y0), (x1, y1) in zip(reversed(self.model.path[:-1]), reversed(self.model.path[1:])):
            walked += math.hypot(x1 - x0, y1 - y0)
            if walked >= distance:
                target = (x0, y0)
                break
        if target is None:
            return None
        c, s = math.cos(pose[2]), math.sin(pose[2])
        dx, dy = target[0] - pose[0], target[1] - pose[1]
        ahead, left = c * dx + s * dy, -s * dx + c * dy
        if ahead > -0.05:  # not behind: backing up does not lead there
            return None
        curvature = 2.0 * left / (ahead * ahead + left * left)
        v = -ESCAPE_SPEED
        return v, max(-ESCAPE_TURN, min(ESCAPE_TURN, v * curvature))

    def safe_drive(self, pose: Pose, v: float, w: float, config: SafetyConfig = SafetyConfig(),
                   escaping: bool = False) -> Tuple[float, float]:
        """A direct command made safe: the footprint, rolled forward, must touch no obstacle and no tile.

        A turn on the spot that has to be slowed or stopped is turned the other way instead when that
        way is free, and keeps turning that way while the same turn is asked for (no dithering), until
        that way is blocked in turn and the first one is free again. ``escaping`` (a way out chosen by
        :meth:`escape_command`) may move toward a tile: only the swept footprint is checked.
        """
        points = self.model.nearby_points(pose)
        if v != 0.0 and not escaping and self._boxed_in_by_tiles(pose, v, w, config):
            v = 0.0  # never drive into a spot next to a tile where the robot could not turn round
        turn_on_spot = v == 0.0 and w != 0.0
        if not turn_on_spot:
            self._flipped_turn = 0.0
        elif self._flipped_turn == math.copysign(1.0, w):
            w = -w
        safe_v, safe_w, limited = safe_command(points, v, w, self._escape_safety(config) if escaping else config)
        if turn_on_spot and limited:
            # the way it turns is blocked: take the other way if that one is free (back to the one
            # asked for when a flipped turn runs into something in its turn)
            other_v, other_w, other_limited = safe_command(points, 0.0, -w, config)
            if not other_limited:
                self._flipped_turn = 0.0 if self._flipped_turn else math.copysign(1.0, w)
                return other_v, other_w
        return safe_v, safe_w

    def _boxed_in_by_tiles(self, pose: Pose, v: float, w: float, config: SafetyConfig) -> bool:
        """Whether (v, w) held for the safety horizon ends with a tile inside the robot's turning circle."""
        tiles = self.model.tile_cells()
        if tiles.size == 0:
            return False
        end = arc_poses(v, w, config.horizon, config.step, config.min_horizon_distance)[-1]
        c, s = math.cos(pose[2]), math.sin(pose[2])
        ex, ey = pose[0] + c * end[0] - s * end[1], pose[1] + s * end[0] + c * end[1]
        radius = TURN_RADIUS + config.margin
        now_near = np.hypot(tiles[:, 0] - pose[0], tiles[:, 1] - pose[1]).min()
        then_near = np.hypot(tiles[:, 0] - ex, tiles[:, 1] - ey).min()
        return bool(then_near < radius and then_near < now_near)  # moving away from a tile is always allowed
