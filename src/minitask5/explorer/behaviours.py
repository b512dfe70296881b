"""The explorer's behaviours and the subsumption arbiter that runs them.

Priority, highest first: avoid obstacle > avoid blue tile > red object > green object >
look around (off by default) > explore. Each cycle the highest behaviour that wants control
takes it; the one it replaces is suppressed (it cancels its goal or stops its command) and
resumes later. Behaviours see a :class:`Context` and answer with a :class:`Command`. Speeds
in m/s and rad/s, distances in m, angles in rad (left positive), times in sim seconds.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Callable, List, Optional, Sequence, Tuple

from minitask5.explorer.giveup import GivenUp, RetryConfig, Unreached
from minitask5.explorer.model import ObjectInView
from minitask5.explorer.progress import CycleMotion, MotionClock
from minitask5.explorer.safety import ESCAPE_SPEED
from minitask5.explorer.targets import Target
from minitask5.common.geometry import Pose, wrap_angle
from minitask5.mapping.blacklist import Blacklist

QUARTER_TURN = math.pi / 2  # rad: turning this far from an obstacle ahead clears the front sector
HOLD_MIN_MOTION = 0.05  # m: with goal_hold_time, a goal that moved the robot less in its hold
HOLD_MIN_TURN = 0.2  # rad: and turned it less, is unreachable
NO_WAY_IN = "no way in wide enough for the body"
PROGRESS_DISTANCE = 0.3  # m: an interrupted target the robot got this much nearer to was no fruitless interruption
MIN_TURN_CHECK = 0.8  # rad: at least as far as safe_drive checks a turn (1 s at the 0.8 rad/s turn speed)
EASE_BACK_SPEED = 0.05  # m/s: backing straight off an obstacle too near to turn in front of
ESCAPE_HOLD = 1.0  # s an escape move of obstacle avoidance goes on before another is chosen
MIN_MOTION = 0.1  # m: driving less than this is not moving (a goal stalls, a robot with goals failing is wedged)
# rad of the start's look round: a circle but for the camera's field of view, which takes in the rest
START_LOOK_ANGLE = 2.0 * math.pi - 1.0
VIEW_GRACE_CHECKS = 2  # checks in a row a camera goal missing from the targets is kept while its area is still unseen
VIEW_AREA_RADIUS = 1.0  # m round a camera goal's look_at in which its area's unseen floor is counted
TILE_TURN_TIME = 10.0  # s with a tile ahead all the while after which avoiding it backs along the path
TILE_HOLD_LIMIT = 20.0  # s with a tile ahead all the while after which avoiding it hands control back
TILE_QUIET_TIME = 15.0  # s after that hand-back in which a tile ahead does not take control again
TRIGGER_WINDOW = 10.0  # s: tile triggers this soon after the last one count toward blue_escape_count
TILE_TRIGGER_MOTION = 0.005  # m a cycle's forward motion must exceed for a tile ahead to trigger (0.05 m/s at 10 Hz)
SPOT_TURN = 0.01  # rad a cycle's turn must reach (0.1 rad/s at 10 Hz) to be a turn on the spot for avoid obstacle
SPOT_DRIFT = 0.002  # m a turn on the spot may move the body either way in a cycle (0.02 m/s at 10 Hz)
SAME_OBJECT = 0.8  # m: a blob this near where an approach ended, or near a found object, is that object
LOST_TIME = 1.5  # s an approach goes on turning toward an object out of view
SEARCH_TURN = 0.4  # rad/s: the turn toward where an object was last seen


@dataclass
class Context:
    """A cycle's view of the world, assembled by the ROS layer from the latest data."""

    now: float
    pose: Optional[Pose]
    front_range: float  # m, nearest laser return in the front sector
    back_range: float  # m, nearest return behind
    left_space: float  # m, mean clearance on the left half
    right_space: float  # m, mean clearance on the right half
    tile_ahead: bool
    tile_side: float  # +1: tiles mostly on the left
    objects: List[ObjectInView]
    goal_state: str  # "idle", "active", "succeeded", "aborted", "unavailable"
    targets: Callable[[Blacklist], List[Target]]
    # whether a turn on the spot by this angle (rad) to the left, and to the right, keeps the body clear
    turn_room: Callable[[float], Tuple[bool, bool]] = lambda angle: (True, True)
    # whether a direct drive (v, w) would go through the safety filter unchanged
    drive_ok: Callable[[float, float], bool] = lambda v, w: True
    # a way out (v, w) when the body can neither turn on the spot nor back straight off (None: none)
    escape: Callable[[], Optional[Tuple[float, float]]] = lambda: None
    path_length: float = 0.0  # m driven since the mission started
    # what the map holds around (x, y) m (cell counts), to tell when it has changed there
    map_signature: Callable[[float, float], Tuple[int, ...]] = lambda x, y: ()
    # unknown regions seen through gaps no path of the body's passes (kind "closed"), asked at the end only
    closed_regions: Callable[[], List[Target]] = lambda: []
    # m^2 of reachable floor the camera has not seen within a radius (m) of (x, y) m
    unseen_m2: Callable[[float, float, float], float] = lambda x, y, radius: 0.0
    # sim s of the latest scan the grid took (-inf: none yet); "nothing left" counts only on a map that is
    # being updated: before the first scan is placed (its transform late) the grid is empty, not explored
    map_updated_at: float = -math.inf
    hold: Optional[str] = None  # why the robot must stand still this cycle (a stale scan, a blind camera, a pause)
    # how the robot moved since the previous cycle: noted by the arbiter, once a cycle, for every behaviour
    motion: CycleMotion = field(default_factory=CycleMotion)


@dataclass
class Command:
    """What a behaviour asks for this cycle: a direct velocity, a move_base goal, a cancel, or nothing."""

    drive: Optional[Tuple[float, float]] = None
    goal: Optional[Tuple[float, float, float]] = None
    cancel: bool = False
    done: Optional[str] = None  # the mission is over, with this reason
    escaping: bool = False  # ``drive`` is a way out of a tight spot: the safety filter only checks the sweep


@dataclass(frozen=True)
class BehaviourConfig:
    obstacle_distance: float = 0.30
    back_obstacle_distance: float = 0.20
    clear_margin: float = 0.08
    obstacle_on_turns: bool = False  # True: a return near ahead triggers avoid obstacle in turns on the spot too
    turn_speed: float = 0.8
    blue_escape_count: int = 3
    approach_speed: float = 0.2
    approach_slow_speed: float = 0.1
    approach_slow_distance: float = 0.75
    stop_distance: float = 0.5
    approach_timeout: float = 25.0
    approach_found_objects: bool = False  # True: approach on to stop_distance after the announcement (original design)
    steer_gain: float = 1.5
    goal_reselect_period: float = 2.0
    goal_timeout: float = 90.0  # s a single goal may stay active before it is cancelled and blacklisted
    goal_min_speed: float = 0.1  # m/s: a goal whose path is long may stay active its path length at this speed
    goal_stall_time: float = 30.0  # s an active goal may go without the robot driving 0.1 m
    wedge_time: float = 20.0  # s: a goal failing after the robot drove under MIN_MOTION for this long: back out
    back_out_distance: float = 0.4  # m driven back along the way it came out of a wedge (0: never)
    goal_max_interruptions: int = 4  # fruitless interruptions of one target before it is given up
    done_patience: float = 3.0
    blacklist_tolerance: float = 0.4
    goal_retries: int = 2  # times a failed goal is tried again before it is given up for good
    goal_retry_after: float = 60.0  # s a failed goal is kept out after its first failure (doubled each time)
    goal_hold_time: float = 0.0  # s: > 0 cancels every goal this long after sending it (the original design's loop)
    spin_every_distance: float = 0.0  # m: > 0 turns a full circle on the spot after driving this far
    start_spin_speed: float = 0.0  # rad/s of one look round on the spot at the start (0: none)


class Behaviour:
    name = "behaviour"
    holds = False  # True: when it runs, the others only hold (see HoldStill)

    def observe(self, ctx: Context) -> None:
        """Update what the behaviour tracks (its triggers, its target) from this cycle's view; called by the
        arbiter just before :meth:`wants`, which only answers."""

    def hold(self) -> None:
        """HoldStill holds the robot still before this behaviour is asked (a pause, a stale scan, a blind
        camera): whatever the behaviour times must not count that wait."""

    def goal_ended(self, ctx: Context) -> None:
        """The move_base goal ended (``ctx.goal_state``: succeeded or aborted) in a cycle this active behaviour
        does not act in (a hold, or a takeover): the outcome is given once, so it is handed over here."""

    def wants(self, ctx: Context) -> bool:
        raise NotImplementedError

    def act(self, ctx: Context) -> Command:
        raise NotImplementedError

    def suppress(self) -> Command:
        """Stop cleanly because a higher behaviour took over."""
        return Command(drive=(0.0, 0.0))


class HoldStill(Behaviour):
    """Stand still and cancel the goal while the mission must not decide (``Context.hold`` says why: the latest
    scan is stale, and the robot never drives blind; the camera is blind; a pause). First in the priority list.
    A hold is no takeover: the behaviour that was active stays so, unsuppressed, and every behaviour's timers
    leave the wait out (the arbiter calls their :meth:`Behaviour.hold`)."""

    name = "hold still"
    holds = True

    def __init__(self, config: BehaviourConfig):
        self.config = config

    def wants(self, ctx: Context) -> bool:
        return ctx.hold is not None

    def act(self, ctx: Context) -> Command:
        return Command(drive=(0.0, 0.0), cancel=True)


class AvoidObstacle(Behaviour):
    """A return nearer than ``obstacle_distance`` in the front sector while the robot drives or stands (or turns
    on the spot, with ``obstacle_on_turns``): turn toward the freer side until clear (see :meth:`act`)."""

    name = "avoid obstacle"

    def __init__(self, config: BehaviourConfig):
        self.config = config
        self.turning = 0.0  # +1 left, -1 right, 0 not avoiding
        self.start_yaw = 0.0  # rad, heading when this side was chosen
        self.switched = False  # the side was switched once in this avoidance: from now on, ease back instead
        self.escape: Optional[Tuple[float, float]] = None  # (v m/s, w rad/s) of the escape move under way
        self.escape_until = -math.inf  # s: when it may be replaced

    def wants(self, ctx: Context) -> bool:
        limit = self.config.obstacle_distance + (self.config.clear_margin if self.turning else 0.0)
        if ctx.front_range >= limit:
            return False
        # a turn on the spot (move_base facing its path) sweeps the front sector over things beside the body
        # without nearing them; turned back each time, the two locked in a dance in an L's corner (pocket s10)
        return bool(self.turning) or self.config.obstacle_on_turns \
            or not ctx.motion.turning_on_the_spot(SPOT_TURN, SPOT_DRIFT)

    def act(self, ctx: Context) -> Command:
        if self.escape is not None and ctx.now < self.escape_until:
            # chosen afresh each cycle, the moves out of a door frame took turns (back along the path, a short
            # drive, a turn either way, the turn this side) and the body dithered on the spot until ``stuck``
            return Command(drive=self.escape, cancel=True, escaping=True)
        self.escape = None
        yaw = ctx.pose[2] if ctx.pose is not None else 0.0
        if not self.turning:
            self.turning = 1.0 if ctx.left_space >= ctx.right_space else -1.0
            self.start_yaw = yaw
        # a quarter turn from where the avoidance began clears the front sector; room is needed for the rest
        turned = abs(wrap_angle(yaw - self.start_yaw))
        room_left, room_right = ctx.turn_room(max(QUARTER_TURN - turned, MIN_TURN_CHECK))
        room = room_left if self.turning > 0 else room_right
        if not room and not self.switched and ctx.turn_room(QUARTER_TURN)[0 if self.turning < 0 else 1]:
            # this side has no room to swing the body round but the other has: switch, once (no dithering)
            self.turning, self.start_yaw, self.switched, room = -self.turning, yaw, True, True
        cramped = ctx.front_range < 0.5 * self.config.obstacle_distance or not room
        if cramped:
            if ctx.back_range > self.config.back_obstacle_distance and ctx.drive_ok(-EASE_BACK_SPEED, 0.0):
                return Command(drive=(-EASE_BACK_SPEED, 0.0), cancel=True)  # no room to turn on the spot: ease back
            if not room:  # nor to back straight off: back along the way it came, or the first arc that is free
                way_out = ctx.escape()
                if way_out is not None:
                    self.escape, self.escape_until = way_out, ctx.now + ESCAPE_HOLD
                    return Command(drive=way_out, cancel=True, escaping=True)
        return Command(drive=(0.0, self.turning * self.config.turn_speed), cancel=True)

    def suppress(self) -> Command:
        self.turning, self.switched, self.escape = 0.0, False, None
        return Command(drive=(0.0, 0.0))


class AvoidTile(Behaviour):
    """A tile in the strip just ahead of the body while it drives forward onto it: turn away (see :meth:`act`).

    Only forward motion triggers it: a robot turning on the spot (the navigator facing its path, which passes
    between two tiles) sweeps the strip over a tile 0.4 m off without driving toward it, and turning it back
    each time locked the two in a dance until the mission ended stuck. Once triggered it holds while the tile
    stays ahead, for TILE_HOLD_LIMIT at most: a body between a tile and walls that neither turns nor a way out
    clears (training seed 3, tuned gain weight: 136 s on the spot, then ``stuck``) hands control back for
    TILE_QUIET_TIME, to goals that the planner keeps off the tile."""

    name = "avoid blue tile"

    def __init__(self, config: BehaviourConfig):
        self.config = config
        self.triggers = 0
        self.active = False
        self.turn_left = 0.0
        self.turn_around_until: Optional[float] = None
        self.last_release = -math.inf
        self.active_since = math.inf  # s: when the tile ahead came (inf: none ahead)
        self.quiet_until = -math.inf  # s: handed control back after TILE_HOLD_LIMIT; no trigger until then

    def observe(self, ctx: Context) -> None:
        """Count the triggers: ``blue_escape_count`` of them, each within TRIGGER_WINDOW of the last release,
        start a half turn."""
        if self.active and ctx.now - self.active_since >= TILE_HOLD_LIMIT:
            self.active, self.last_release = False, ctx.now
            self.quiet_until, self.turn_around_until = ctx.now + TILE_QUIET_TIME, None
        wanted = self._wanted(ctx)
        if wanted and not self.active:
            self.active, self.active_since = True, ctx.now
            self.triggers = self.triggers + 1 if ctx.now - self.last_release < TRIGGER_WINDOW else 1
            self.turn_left = -ctx.tile_side
            if self.triggers >= self.config.blue_escape_count:
                self.turn_around_until = ctx.now + math.pi / self.config.turn_speed
                self.triggers = 0
        if not wanted and self.active:
            self.active = False
            self.last_release = ctx.now

    def _wanted(self, ctx: Context) -> bool:
        if ctx.now < self.quiet_until:
            return False
        # a first pose (no motion known yet) counts as driving: the guard errs on the safe side
        tile = ctx.tile_ahead and (self.active or ctx.motion.forward > TILE_TRIGGER_MOTION)
        return tile or (self.turn_around_until is not None and ctx.now < self.turn_around_until)

    def wants(self, ctx: Context) -> bool:
        return self._wanted(ctx)

    def act(self, ctx: Context) -> Command:
        """Turn away from the tile; the other way where only that one has room; else back straight off,
        else take a way out (a robot beside a tile and a wall may have room for neither turn)."""
        turn = self.turn_left * self.config.turn_speed
        if ctx.now - self.active_since >= TILE_TURN_TIME:
            # turned for a full circle's time with a tile still ahead (tiles all round, as placed from a drifting
            # pose): back along the way it came, where the body has been
            way_out = ctx.escape()
            if way_out is not None:
                return Command(drive=way_out, cancel=True, escaping=True)
        room_left, room_right = ctx.turn_room(MIN_TURN_CHECK)
        if room_left if turn > 0 else room_right:
            return Command(drive=(0.0, turn), cancel=True)
        if room_right if turn > 0 else room_left:
            return Command(drive=(0.0, -turn), cancel=True)
        if ctx.back_range > self.config.back_obstacle_distance and ctx.drive_ok(-EASE_BACK_SPEED, 0.0):
            return Command(drive=(-EASE_BACK_SPEED, 0.0), cancel=True)
        way_out = ctx.escape()
        if way_out is not None:
            return Command(drive=way_out, cancel=True, escaping=True)
        return Command(drive=(0.0, turn), cancel=True)

    def suppress(self) -> Command:
        self.active = False
        self.turn_around_until = None
        return Command(drive=(0.0, 0.0))


class ApproachObject(Behaviour):
    """Steer onto an object of one class not approached yet, slow down near it, stop at stop_distance.

    The approach keeps a new object in view until it has been seen often enough to be found; it
    ends there unless ``approach_found_objects`` (the original design drove on to stop_distance,
    which adds nothing once the position is estimated). Each object is approached once: where an
    approach ended is remembered, and blobs there are not approached again (the memory has them).
    """

    def __init__(self, cls: str, config: BehaviourConfig):
        self.cls = cls
        self.name = f"{cls} object"
        self.config = config
        self.started: Optional[float] = None
        self.last_seen: float = -math.inf
        self.done_near: List[Tuple[float, float]] = []  # where approaches ended, not to be repeated
        self.target: Optional[ObjectInView] = None

    def _candidate(self, ctx: Context) -> Optional[ObjectInView]:
        new = [o for o in ctx.objects if o.cls == self.cls and (self.config.approach_found_objects or not o.known)
               and all(math.hypot(o.x - x, o.y - y) > SAME_OBJECT for x, y in self.done_near)]
        return min(new, key=lambda o: o.range) if new else None

    def observe(self, ctx: Context) -> None:
        """Take the nearest new object of the class in view as the target; end the approach once it is
        announced, or out of view for LOST_TIME."""
        candidate = self._candidate(ctx)
        if candidate is not None:
            self.target, self.last_seen = candidate, ctx.now
            if self.started is None:
                self.started = ctx.now
        elif self.started is not None and self._target_found(ctx):
            self._finish()  # announced: its position is estimated, exploring goes on
        elif self.started is None or ctx.now - self.last_seen >= LOST_TIME:
            self._finish()

    def wants(self, ctx: Context) -> bool:
        return self.started is not None  # lost for a moment (under LOST_TIME): keep turning toward where it was

    def _target_found(self, ctx: Context) -> bool:
        target = self.target
        return (not self.config.approach_found_objects and target is not None
                and any(o.cls == self.cls and o.known and math.hypot(o.x - target.x, o.y - target.y) <= SAME_OBJECT
                        for o in ctx.objects))

    def act(self, ctx: Context) -> Command:
        cfg = self.config
        assert self.target is not None and self.started is not None
        seen_now = ctx.now - self.last_seen < 1e-6
        if ctx.now - self.started > cfg.approach_timeout or ctx.tile_ahead:
            self._finish()
            return Command(drive=(0.0, 0.0), cancel=True)
        if not seen_now:
            return Command(drive=(0.0, math.copysign(SEARCH_TURN, self.target.bearing)), cancel=True)
        distance = min(self.target.range, ctx.front_range)
        if distance <= cfg.stop_distance:
            self._finish()  # stopped in front of it, in view: the nearest sightings weigh most
            return Command(drive=(0.0, 0.0), cancel=True)
        speed = cfg.approach_slow_speed if distance < cfg.approach_slow_distance else cfg.approach_speed
        w = max(-1.0, min(1.0, cfg.steer_gain * self.target.bearing))
        v = speed * max(0.0, math.cos(self.target.bearing))
        return Command(drive=(v, w), cancel=True)

    def _finish(self) -> None:
        if self.target is not None and self.started is not None:
            self.done_near.append((self.target.x, self.target.y))
        self.started, self.target = None, None

    def suppress(self) -> Command:
        return Command(drive=(0.0, 0.0))


class LookAround(Behaviour):
    """Look round on the spot: once at the start at ``start_spin_speed`` (off when 0), and a full circle after
    every ``spin_every_distance`` m driven (off when 0).

    The start's look takes in the floor all round the spawn in a few seconds (without it the explorer went for
    three views of it in turn, 8-12 s of short drives and turns). The periodic spin is the original design's,
    kept as an option so that it can be compared; the camera coverage layer makes it unnecessary by default.
    Either is given up after twice its time where the body has no room to turn (the safety filter holds the
    turn): a periodic spin that waited for room stood still until the mission was called stuck.
    """

    name = "look around"

    def __init__(self, config: BehaviourConfig):
        self.config = config
        self.spun_at_length = 0.0  # path length (m) at the end of the latest spin
        self.turned = 0.0  # rad turned in the current spin
        self.last_yaw: Optional[float] = None
        self.start_due = config.start_spin_speed > 0.0  # the start's look is still to come (or under way)
        self.began: Optional[float] = None  # s: when the spin under way began

    def wants(self, ctx: Context) -> bool:
        if ctx.pose is None:
            return False
        if self.start_due:
            return True
        every = self.config.spin_every_distance
        return every > 0.0 and ctx.path_length - self.spun_at_length >= every

    def act(self, ctx: Context) -> Command:
        yaw = ctx.pose[2]
        if self.last_yaw is not None:
            self.turned += abs(wrap_angle(yaw - self.last_yaw))
        self.last_yaw = yaw
        if self.began is None:
            self.began = ctx.now
        starting = self.start_due
        angle = START_LOOK_ANGLE if starting else 2.0 * math.pi
        speed = self.config.start_spin_speed if starting else self.config.turn_speed
        blocked = ctx.now - self.began > 2.0 * angle / speed + 1.0
        if self.turned >= angle or blocked:
            self.spun_at_length, self.turned, self.last_yaw, self.start_due = ctx.path_length, 0.0, None, False
            self.began = None
            return Command(drive=(0.0, 0.0))
        return Command(drive=(0.0, speed), cancel=True)

    def suppress(self) -> Command:
        self.last_yaw = None  # resumes, counting what is left of the circle
        return Command(drive=(0.0, 0.0))


class BackOut:
    """The way out of a wedge: where move_base's own recoveries cannot move the body (a 0.5 m slot beside a box:
    DWA finds no command, the rotate recovery sees a collision), every goal fails from the same spot until the
    robot backs out. A goal that fails after ``wedge_time`` s without the robot driving MIN_MOTION starts a drive
    of ``back_out_distance`` m along the way it came (the mission's escape command)."""

    def __init__(self, config: BehaviourConfig, log: Callable[[str], None]):
        self.config = config
        self.log = log
        self.clock = MotionClock(MIN_MOTION)  # the robot is wedged: kept through sends, stopped by a pause
        self.until, self.start = -math.inf, 0.0  # under way till when (s), from which path length (m)

    def after_failure(self, ctx: Context) -> None:
        """A goal failed: start the way out if the robot has been wedged long enough."""
        still_for = self.clock.still_for(ctx.now)
        if self.config.back_out_distance > 0.0 and still_for >= self.config.wedge_time:
            self.log(f"explorer: wedged ({still_for:.0f} s without driving "
                     f"{MIN_MOTION:.1f} m): backing out along the way it came")
            self.start = ctx.path_length
            self.until = ctx.now + 2.0 * self.config.back_out_distance / ESCAPE_SPEED

    def command(self, ctx: Context) -> Optional[Command]:
        """The drive of the way out while one is under way (None: none, or it is over)."""
        if ctx.now >= self.until:
            return None
        way_out = ctx.escape() if ctx.path_length - self.start < self.config.back_out_distance else None
        if way_out is None:
            self.until = -math.inf
            return None
        return Command(drive=way_out, cancel=True, escaping=True)


class Explore(Behaviour):
    """Send the best target to move_base; keep it until reached, failed, or no longer useful.

    A goal that was reached is not chosen again: what is still unseen there cannot be seen from there,
    so a frontier that survives a visit is offered again with a goal away from it (WorldModel.targets).
    A goal that failed is kept out for a back-off and retried (explorer/giveup.py). A target's ``goal_timeout`` runs
    from when it was first sent, through interruptions by higher behaviours, and a target is given up
    after ``goal_max_interruptions`` interruptions each of which left the robot no nearer to it
    (obstacle avoidance in a tight spot undoing the drive): sending it again will not reach it. A goal
    dropped from outside (a pause, a stale scan, a lost goal) or by ``goal_hold_time`` is no interruption.
    """

    name = "explore"

    def __init__(self, config: BehaviourConfig, log: Callable[[str], None] = lambda text: None):
        self.config = config
        self.log = log
        self.goal: Optional[Target] = None
        self.sent = False
        self.sent_at = -math.inf
        self.last_target: Optional[Tuple[float, float]] = None
        self.interrupted = False  # suppressed by a higher behaviour since the latest send
        self.fruitless = 0  # interruptions of last_target after which the robot was no nearer to it
        self.distance_at_send = math.inf  # m from the robot to last_target at its latest send
        self.checked_at = -math.inf
        self.given_up = GivenUp(RetryConfig(config.blacklist_tolerance, config.goal_retries, config.goal_retry_after))
        self.unreached: List[Unreached] = []  # set when the mission ends: targets left, given up for good
        self.nothing_since: Optional[float] = None  # start of the unbroken run of acts that found no target
        self.found_nothing = False  # whether the latest act found no target
        self.goals_sent = 0
        self.last_send = -math.inf  # sim s of the latest send of the current goal
        self.stall_clock = MotionClock(MIN_MOTION)  # the goal under way stalls: restarted at each send
        self.length_at_send = 0.0  # path length (m) at the latest send
        self.yaw_at_send = 0.0  # heading (rad) at the latest send
        self.back_out = BackOut(config, log)
        self.view_misses = 0  # checks in a row the camera goal under way was missing from the targets

    def wants(self, ctx: Context) -> bool:
        return True

    def act(self, ctx: Context) -> Command:
        if not self.found_nothing:
            self.nothing_since = None  # the patience counts only acts in a row that all found nothing
        self.found_nothing = False
        if ctx.goal_state == "unavailable":
            return Command(drive=(0.0, 0.0))
        self.back_out.clock.note(ctx.now, ctx.path_length)
        if self.goal is not None and self.sent and ctx.goal_state == "idle":
            self.sent = False  # dropped from outside (a pause, a stale scan, another client): send it again
        if self.goal is not None and self.sent:
            verdict = self._check_goal(ctx)
            if verdict is not None:
                return verdict
        backing = self.back_out.command(ctx)
        if backing is not None:
            return backing
        self.checked_at = ctx.now
        targets = self._current_targets(ctx)
        if not targets:
            return self._nothing_left(ctx)
        if self.goal is not None and self.sent and self._keeps_goal(targets, ctx):
            return Command()
        return self._send(targets[0], ctx)

    def _keeps_goal(self, targets: Sequence[Target], ctx: Context) -> bool:
        """Whether the goal under way stays: the targets still offer it, or it is a camera goal missing from
        them for at most VIEW_GRACE_CHECKS checks in a row while half its area is still unseen. The end sweep's view
        of a sliver is missed now and then (a cycle's path estimate, a view just under the area it must take in);
        dropped at once, the robot turned for another sliver and back, to and fro until the time limit."""
        assert self.goal is not None
        if _still_useful(self.goal, targets, self.config.blacklist_tolerance):
            self.view_misses = 0
            return True
        look_at = self.goal.look_at
        if look_at is None or self.view_misses >= VIEW_GRACE_CHECKS \
                or ctx.unseen_m2(look_at[0], look_at[1], VIEW_AREA_RADIUS) < self.goal.gain_m2 / 2.0:
            return False
        self.view_misses += 1
        return True

    def _current_targets(self, ctx: Context) -> List[Target]:
        """The targets to choose from: failed goals whose surroundings changed come back, and the ones waiting
        for a retry come back at once when nothing else is left."""
        for entry in self.given_up.revive_changed(ctx.now, ctx.map_signature, _position(ctx)):
            self.log(f"explorer: the map round ({entry.x:.2f}, {entry.y:.2f}) has changed since it failed: "
                     f"trying it again")
        targets = self._targets(ctx, self.given_up.kept_out(ctx.now))
        if not targets and self.given_up.retry_now(ctx.now):
            self.log("explorer: nothing else left: trying the goals given up for a while again")
            targets = self._targets(ctx, self.given_up.kept_out(ctx.now))
        return targets

    def _nothing_left(self, ctx: Context) -> Command:
        """No target: the mission ends after ``done_patience`` s of it (acts in a row, no hold or takeover
        between) on a map that is being updated."""
        self.goal, self.found_nothing = None, True
        if self.nothing_since is None and math.isfinite(ctx.map_updated_at):
            self.nothing_since = ctx.now
        if self.nothing_since is not None and ctx.now - self.nothing_since >= self.config.done_patience \
                and ctx.map_updated_at >= self.nothing_since:
            self.unreached = self._unreached(ctx)
            return Command(cancel=True, done="unreachable" if self.unreached else "explored")
        return Command(cancel=self.sent)

    def _send(self, chosen: Target, ctx: Context) -> Command:
        """Send ``chosen`` (a new target starts its clock; one sent again after an interruption does not, and is
        given up after ``goal_max_interruptions`` that left the robot no nearer)."""
        cfg = self.config
        same = self.last_target is not None and math.hypot(chosen.x - self.last_target[0],
                                                           chosen.y - self.last_target[1]) <= cfg.blacklist_tolerance
        distance = _distance_to(chosen, ctx)
        if not same:
            self.last_target, self.sent_at, self.fruitless = (chosen.x, chosen.y), ctx.now, 0
            self.log(f"explorer: next target: {describe(chosen)}")
        elif self.interrupted:
            self.fruitless = self.fruitless + 1 if distance > self.distance_at_send - PROGRESS_DISTANCE else 0
            if self.fruitless >= cfg.goal_max_interruptions:
                self._fail(chosen.x, chosen.y, f"interrupted {self.fruitless} times without getting nearer",
                           ctx)
                self.last_target, self.interrupted = None, False
                return self._give_up(None, ctx)
        self.interrupted, self.distance_at_send = False, distance
        self.goal, self.sent, self.last_send, self.view_misses = chosen, True, ctx.now, 0
        self.stall_clock.restart(ctx.now, ctx.path_length)
        self.length_at_send = ctx.path_length
        self.yaw_at_send = ctx.pose[2] if ctx.pose is not None else 0.0
        self.goals_sent += 1
        return Command(goal=(chosen.x, chosen.y, chosen.yaw))

    def _time_allowed(self) -> float:
        """Seconds the goal under way may stay active: ``goal_timeout``, or its path length (m, when chosen) at
        ``goal_min_speed`` when that is longer: a far goal under a slower planner (move_base with DWA drove 13 m
        goals at the end of a mission and had each cancelled after 90 s, short of it)."""
        cfg = self.config
        path = self.goal.path_m if self.goal is not None and math.isfinite(self.goal.path_m) else 0.0
        return max(cfg.goal_timeout, path / cfg.goal_min_speed) if cfg.goal_min_speed > 0.0 else cfg.goal_timeout

    def _check_goal(self, ctx: Context) -> Optional[Command]:
        """What becomes of the goal under way: the command that ends the cycle (kept, or given up and cancelled),
        or None to choose a target now (reached, aborted, or due for a check against the targets)."""
        cfg = self.config
        assert self.goal is not None
        if ctx.goal_state == "succeeded":
            # been there and looked: what is still unseen or unknown there cannot be seen from there
            self.given_up.visit(self.goal.x, self.goal.y)
            self.goal = None
        elif ctx.goal_state == "aborted":
            self._give_up("move_base aborted it", ctx)
        elif ctx.now - self.sent_at > self._time_allowed():  # since first sent, interruptions included
            return self._give_up(f"still active after {self._time_allowed():.0f} s", ctx)
        elif self._stalled(ctx):
            return self._give_up(f"the robot did not move for {cfg.goal_stall_time:.0f} s", ctx)
        elif cfg.goal_hold_time > 0.0 and ctx.now - self.last_send >= cfg.goal_hold_time:
            # as the original did: run for a while, cancel, choose again; unreachable if it did not move
            moved = self._moved_since_send(ctx)
            return self._give_up(None if moved else f"no movement in {cfg.goal_hold_time:.1f} s", ctx)
        elif ctx.now - self.checked_at < cfg.goal_reselect_period:
            return Command()
        return None

    def _give_up(self, why: Optional[str], ctx: Context) -> Command:
        """Drop the goal under way (counted as a failure with ``why``, unless None; a ``one_try`` target, a sliver
        of the end sweep, is given up for good at once) and cancel it; a failure of a robot that has not driven
        for ``wedge_time`` starts a way out (:class:`BackOut`)."""
        if why is not None and self.goal is not None:
            self._fail(self.goal.x, self.goal.y, why, ctx, for_good=self.goal.one_try)
            self.back_out.after_failure(ctx)
        self.goal, self.sent = None, False
        return Command(cancel=True)

    def hold(self) -> None:
        self.back_out.clock.hold()  # a pause is not a wedge: the clock starts again at the next act
        self.found_nothing = False  # nor a wait for the end: its patience starts again too

    @property
    def blacklist(self) -> Blacklist:
        """Goals kept out of the choice: visited ones, and failed ones given up or waiting for a retry."""
        return self.given_up.all_goals()

    @staticmethod
    def _targets(ctx: Context, kept_out: Blacklist) -> List[Target]:
        return [t for t in ctx.targets(kept_out) if (t.x, t.y) not in kept_out]  # whatever the source

    def _fail(self, x: float, y: float, why: str, ctx: Context, for_good: bool = False) -> None:
        now = ctx.now
        entry = self.given_up.fail(x, y, why, now, ctx.map_signature(x, y), _position(ctx), for_good)
        later = (f"tried again in {entry.retry_at - now:.0f} s at the earliest" if math.isfinite(entry.retry_at)
                 else "given up" if entry.failures == 1 else f"given up after {entry.failures} tries")
        self.log(f"explorer: goal ({x:.2f}, {y:.2f}): {why}: {later}")

    def _unreached(self, ctx: Context) -> List[Unreached]:
        """The targets still there that were given up for good, and the regions no path reaches: where, how
        much, why."""
        found = self._targets(ctx, self.given_up.visited_goals())
        unreached = []
        for target in found:
            if target.kind == "look":
                continue  # its region is named below, with the reason that counts
            why = next((f.why for f in self.given_up.for_good()
                        if math.hypot(f.x - target.x, f.y - target.y) <= self.config.blacklist_tolerance), None)
            if why is not None:
                unreached.append(Unreached(target.x, target.y, target.gain_m2, target.kind, why))
        for region in ctx.closed_regions():
            unreached.append(Unreached(region.x, region.y, region.gain_m2, "frontier", NO_WAY_IN))
        return unreached

    def _moved_since_send(self, ctx: Context) -> bool:
        """Whether the robot drove HOLD_MIN_MOTION or turned HOLD_MIN_TURN since the latest send."""
        change = 0.0 if ctx.pose is None else ctx.pose[2] - self.yaw_at_send
        turned = abs(wrap_angle(change))
        return ctx.path_length - self.length_at_send >= HOLD_MIN_MOTION or turned >= HOLD_MIN_TURN

    def _stalled(self, ctx: Context) -> bool:
        """Whether the active goal has gone ``goal_stall_time`` without the robot driving 0.1 m."""
        self.stall_clock.note(ctx.now, ctx.path_length)
        return self.stall_clock.still_for(ctx.now) > self.config.goal_stall_time

    def goal_ended(self, ctx: Context) -> None:
        if self.goal is not None and self.sent:
            self._check_goal(ctx)  # counted as when it acts; a hold's or a takeover's cancel comes after

    def suppress(self) -> Command:
        self.found_nothing = False
        self.interrupted = self.interrupted or self.sent
        self.sent = False  # re-send (or re-choose) when resumed
        self.goal = None
        return Command(cancel=True)


def _position(ctx: Context) -> Optional[Tuple[float, float]]:
    """The robot's (x, y) in m, or None while it has no pose."""
    return (ctx.pose[0], ctx.pose[1]) if ctx.pose is not None else None


def _distance_to(target: Target, ctx: Context) -> float:
    """Metres from the robot to ``target``: its path length when known, else the straight line."""
    if math.isfinite(target.path_m):
        return target.path_m
    if ctx.pose is None:
        return math.inf
    return math.hypot(target.x - ctx.pose[0], target.y - ctx.pose[1])


TARGET_WORDS = {"frontier": "frontier", "sliver": "sliver the camera has not seen",
                "look": "look from near at a region no path reaches"}


def describe(target: Target) -> str:
    """One line on a target for the log: what it is, what it may reveal, how far."""
    what = TARGET_WORDS.get(target.kind, "area the camera has not seen")
    gain = f", {target.gain_m2:.1f} m^2 to reveal" if target.gain_m2 > 0.0 else ""
    away = f", {target.path_m:.1f} m away" if math.isfinite(target.path_m) else ""
    return f"{what} at ({target.x:.2f}, {target.y:.2f}){gain}{away}"


def _still_useful(goal: Target, targets: Sequence[Target], tolerance: float) -> bool:
    """Whether a target still offers ``goal``'s spot, or (a camera target, whose view goal moves as the robot
    does) still looks at the same unseen area: switching between two views of one area is dithering."""
    radius = max(tolerance, 0.5)
    return any(math.hypot(t.x - goal.x, t.y - goal.y) <= radius
               or (goal.look_at is not None and t.look_at is not None
                   and math.hypot(t.look_at[0] - goal.look_at[0], t.look_at[1] - goal.look_at[1]) <= radius)
               for t in targets)


@dataclass
class Arbiter:
    """Runs the highest behaviour that wants control; suppresses the one it replaces. Each cycle it notes how
    the robot moved since the last (``Context.motion``): the behaviours below the one chosen are not asked, and
    a motion each kept for itself spanned the cycles it was skipped."""

    behaviours: List[Behaviour]
    active: Optional[Behaviour] = None
    switches: List[Tuple[float, str]] = field(default_factory=list)
    motion: CycleMotion = field(default_factory=CycleMotion)

    def step(self, ctx: Context) -> Tuple[Command, Behaviour]:
        self.motion.note(ctx.pose)
        ctx = replace(ctx, motion=self.motion)
        chosen = next(b for b in self.behaviours if _observed(b, ctx).wants(ctx))
        if ctx.goal_state in ("succeeded", "aborted") and self.active is not None \
                and (chosen.holds or chosen is not self.active):
            self.active.goal_ended(ctx)
        if chosen.holds:
            self.hold()
            return chosen.act(ctx), chosen
        handover = Command()
        if chosen is not self.active:
            if self.active is not None:
                handover = self.active.suppress()
            self.switches.append((ctx.now, chosen.name))
            self.active = chosen
        command = chosen.act(ctx)
        command.cancel = command.cancel or handover.cancel
        if command.drive is None and command.goal is None and handover.drive is not None:
            command.drive = handover.drive
        return command, chosen

    def hold(self) -> None:
        """The robot holds still this cycle, the behaviours unasked (see Behaviour.hold)."""
        for behaviour in self.behaviours:
            behaviour.hold()

    def reconfigure(self, config: BehaviourConfig) -> None:
        """Give every behaviour a new config (live parameter changes); their state is kept."""
        for behaviour in self.behaviours:
            behaviour.config = config


def _observed(behaviour: Behaviour, ctx: Context) -> Behaviour:
    behaviour.observe(ctx)
    return behaviour


def default_behaviours(config: BehaviourConfig, log: Callable[[str], None]) -> List[Behaviour]:
    return [HoldStill(config), AvoidObstacle(config), AvoidTile(config), ApproachObject("red", config),
            ApproachObject("green", config), LookAround(config), Explore(config, log)]
