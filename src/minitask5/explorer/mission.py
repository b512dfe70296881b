"""The whole search mission, free of ROS: one decision cycle from the latest inputs to a command.

The explorer node (minitask5.ros.explorer_node) turns messages and transforms into a
:class:`CycleInput` at a fixed rate, calls :meth:`Mission.step`, and applies the
:class:`CycleOutput` (goal, cancel, velocity) and publishes. Everything that decides lives here:
waiting for a pose and a usable scan, why the robot must hold still (a stale scan, a blind
camera, a pause: the HoldStill behaviour, first in the priority list), the camera frame checks,
the mission's lifecycle (start, time limit, stuck, the drive back to the start) and, after the
arbiter, the safety filter on direct commands. The mission is handed its logger (as
executive_smach's core is), so it runs the same under rospy, in a unit test, or stepped
in-process against the simulator core.

Poses (x, y m, yaw rad) are in the explorer's working frame (map, or odom with no localiser);
times are the node's clock (sim seconds under /use_sim_time).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Protocol, Sequence

import numpy as np

from minitask5.explorer.behaviours import Arbiter, Command, Context, Explore, default_behaviours
from minitask5.explorer.camera_watch import CameraWatch
from minitask5.explorer.model import WorldModel
from minitask5.explorer.progress import ProgressWatch
from minitask5.explorer.report import report_data, write_report
from minitask5.explorer.settings import behaviour_config, blob_config, model_config
from minitask5.explorer.state import state_bytes
from minitask5.common.files import write_atomic
from minitask5.common.geometry import Pose
from minitask5.mapping.blacklist import Blacklist
from minitask5.perception.camera_model import CameraPose, Intrinsics
from minitask5.perception.objects import TrackedObject
from minitask5.scan import ScanPoints, classify_scan, sectors, zero_means_no_return


class Log(Protocol):
    """Where the mission says what it does; ``every`` (s) throttles a message (0: every time)."""

    def info(self, text: str, every: float = 0.0) -> None: ...

    def warn(self, text: str, every: float = 0.0) -> None: ...

    def error(self, text: str, every: float = 0.0) -> None: ...


@dataclass(frozen=True)
class Names:
    """Topic names as the log should say them (resolved by the node)."""

    scan: str = "scan"
    camera: str = "camera/rgb/image_raw"


@dataclass
class ScanInput:
    """The newest usable scan: its classified beams (laser frame), range_max (m), age (s since its stamp)."""

    points: ScanPoints
    range_max: float
    age: float


@dataclass
class PlacedScan:
    """A scan placed in the working frame, given to the mission once: the laser's pose at the scan's stamp, the
    beams, the thinned beams for the grid (None: the same), and the stamp (s)."""

    laser_pose: Pose
    points: ScanPoints
    grid_points: Optional[ScanPoints]
    stamp: float


@dataclass
class ImageInput:
    """A new camera image: rgb8 pixels (H, W, 3), the camera model, and where the camera was."""

    pixels: np.ndarray
    intrinsics: Intrinsics
    camera: CameraPose


@dataclass
class CycleInput:
    now: float
    pose: Optional[Pose] = None  # the robot's, in ``frame``
    frame: str = "map"
    scan: Optional[ScanInput] = None
    scan_problem: Optional[str] = None  # what was wrong with the newest scan message (None: nothing)
    placed: Optional[PlacedScan] = None
    image: Optional[ImageInput] = None
    goal_state: str = "idle"  # of the move_base goal: idle, active, succeeded, aborted, unavailable


@dataclass
class CycleOutput:
    command: Command = field(default_factory=Command)  # direct drives already through the safety filter
    behaviour: Optional[str] = None  # the behaviour that ran (None: the robot held still, or the mission is over)
    finished: Optional[str] = None  # set on the cycle the search ends, with the reason
    over: bool = False  # set when nothing is left to do (after the drive back to the start, if any)


class Mission:
    """The search: world model, behaviours and arbiter, lifecycle. ``p``: the explorer's parameters (see
    minitask5.explorer.settings); ``on_found`` is called with each object as it is first announced."""

    def __init__(self, p: Dict[str, Any], log: Log, names: Names = Names(),
                 on_found: Callable[[TrackedObject], None] = lambda obj: None):
        self.p = p
        self.log = log
        self.names = names
        self._on_found = on_found
        self.model = WorldModel(model_config(p), on_found=self._found)
        self.arbiter = Arbiter(default_behaviours(behaviour_config(p), log.info))
        self.progress = ProgressWatch(p["stuck_timeout"])
        self.camera = CameraWatch(p, log, names.camera)
        self.started: Optional[float] = None
        self.finished: Optional[str] = None
        self.start_pose: Optional[Pose] = None
        self.pose: Optional[Pose] = None  # the latest pose a cycle decided on
        self.returning_since: Optional[float] = None  # s when the drive back to the start began
        self.returned_home: Optional[bool] = None
        self.paused = False
        self._last_progress = -math.inf

    # ----------------------------------------------------------------- the cycle

    def step(self, inp: CycleInput) -> CycleOutput:
        if self.finished is not None:
            return self._return_home(inp) if self.returning_since is not None else CycleOutput(over=True)
        waiting = self._waiting(inp)
        if waiting is not None:
            return waiting
        assert inp.pose is not None and inp.scan is not None
        hold = self._stale_scan(inp)
        if hold is None:
            self._take(inp)
            hold = "the camera is blind" if self.camera.blind(inp.now) else "paused" if self.paused else None
        command, behaviour = self.arbiter.step(self._context(inp, hold))
        out = CycleOutput(self._safe(command, inp.pose), behaviour.name)
        if behaviour.holds:
            self.progress.hold()  # the wait counts toward neither ``stuck`` nor a wedge
            return out
        self._progress(inp.now, behaviour.name)
        reason = command.done
        if reason is None and self.p["time_limit"] > 0 and inp.now - self.started >= self.p["time_limit"]:
            reason = "time_limit"
        if reason is None and self.progress.stuck(inp.now, self.model.path_length, len(self.model.found_objects())):
            self.log.warn(f"explorer: no motion and no find for {self.p['stuck_timeout']:.0f} s")
            reason = "stuck"
        if reason is not None:
            return self._finish(reason, out, inp.now)
        return out

    def _waiting(self, inp: CycleInput) -> Optional[CycleOutput]:
        """The output of a cycle that has nothing to decide on yet (no pose, no usable scan), or None."""
        if inp.scan_problem is not None:
            self.log.error(f"explorer: {self.names.scan}: unusable scan ({inp.scan_problem}); "
                           + ("dropped" if inp.scan is not None else "waiting for a good one"), every=5.0)
        if inp.scan is None and inp.scan_problem is not None:
            return CycleOutput(Command(drive=(0.0, 0.0)))  # never drive blind
        if inp.pose is None or inp.scan is None:
            self.log.warn("explorer: waiting for " + ("the robot's pose" if inp.pose is None else
                                                      f"a scan on {self.names.scan}"), every=5.0)
            return CycleOutput()
        return None

    def _stale_scan(self, inp: CycleInput) -> Optional[str]:
        """Why HoldStill must hold when the latest scan is too old to drive on (then the cycle takes nothing in),
        else None."""
        assert inp.scan is not None
        if inp.scan.age <= self.p["scan_timeout"]:
            return None
        self.log.warn(f"explorer: the latest scan on {self.names.scan} is {inp.scan.age:.1f} s old: stopped "
                      f"until a fresh one (never driving blind)", every=5.0)
        return "the scan is stale"

    def _take(self, inp: CycleInput) -> None:
        """The cycle's pose, placed scan and fresh image into the world model (the first pose starts the mission)."""
        assert inp.pose is not None
        if self.started is None:
            self.started, self.start_pose = inp.now, inp.pose
            pose = inp.pose
            self.log.info(f"explorer: mission started in frame {inp.frame} at ({pose[0]:.2f}, {pose[1]:.2f})")
        self.model.add_pose(inp.pose)
        self.pose = inp.pose
        if inp.placed is not None:
            self.model.add_scan(inp.placed.laser_pose, inp.placed.points, inp.placed.stamp, inp.placed.grid_points)
        image = inp.image
        if image is not None and self.camera.fresh(image.pixels, image.camera, inp.now):
            self.model.add_image(image.pixels, image.intrinsics, image.camera, inp.now)

    def _safe(self, command: Command, pose: Pose) -> Command:
        if command.drive is not None:
            command.drive = self.model.safety.safe_drive(pose, *command.drive, escaping=command.escaping)
        return command

    def _context(self, inp: CycleInput, hold: Optional[str]) -> Context:
        pose, model = inp.pose, self.model
        assert pose is not None and inp.scan is not None
        around = sectors(inp.scan.points.hit_angles, inp.scan.points.hit_ranges, inp.scan.range_max)
        return Context(
            now=inp.now, pose=pose, front_range=around.front, back_range=around.back, left_space=around.left,
            right_space=around.right, tile_ahead=model.tile_ahead(pose), tile_side=model.tile_side(pose),
            objects=model.objects_in_view, goal_state=inp.goal_state,
            targets=lambda blacklist: model.targets(pose, blacklist),
            turn_room=lambda angle: model.safety.turn_room(pose, angle), path_length=model.path_length,
            drive_ok=lambda v, w: model.safety.drive_ok(pose, v, w), escape=lambda: model.safety.escape_command(pose),
            map_signature=model.map_signature, closed_regions=lambda: model.closed_regions(pose),
            unseen_m2=model.unseen_near,
            map_updated_at=model.grid_stamp, hold=hold)

    def grid_points(self, ranges: Sequence[float], angle_min: float, angle_increment: float, range_min: float,
                    range_max: float, stamp: float) -> Optional[ScanPoints]:
        """A scan's beams thinned to ``~map_beams`` for the grid (a PlacedScan's ``grid_points``), or None: the
        full scan serves (map_beams 0), or the grid does not take the scan stamped ``stamp`` (s)."""
        if self.p["map_beams"] <= 0 or not self.model.grid_due(stamp):
            return None
        return classify_scan(ranges, angle_min, angle_increment, range_min, range_max, beams=self.p["map_beams"],
                             zero_no_return=zero_means_no_return(ranges, self.p["no_return_zero"]))

    # ----------------------------------------------------------------- lifecycle

    def _finish(self, reason: str, out: CycleOutput, now: float) -> CycleOutput:
        self.finished = reason
        out.command = Command(drive=(0.0, 0.0), cancel=True)
        out.finished = reason
        if self.p["return_home"] and self.start_pose is not None:
            x, y, _ = self.start_pose
            self.log.info(f"explorer: returning to the start pose ({x:.2f}, {y:.2f})")
            self.returning_since = now
            out.command = Command(drive=(0.0, 0.0), goal=self.start_pose, cancel=True)
            return out
        out.over = True
        return out

    def _return_home(self, inp: CycleInput) -> CycleOutput:
        """Follow the goal back to the start pose; over once it succeeds, fails or ~return_timeout passes."""
        assert self.returning_since is not None and self.started is not None
        if inp.pose is not None:
            self.model.add_pose(inp.pose)  # the way back counts in the path length
        state = inp.goal_state
        if state in ("active", "unavailable") and inp.now - self.returning_since < self.p["return_timeout"]:
            return CycleOutput()
        self.returned_home = state == "succeeded"
        self.returning_since = None
        if self.returned_home:
            self.log.info("explorer: back at the start pose")
            return CycleOutput(over=True)
        self.log.warn(f"explorer: could not return to the start pose (move_base: {state}, "
                      f"{inp.now - self.started:.0f} s into the mission)")
        return CycleOutput(Command(cancel=True), over=True)

    def _progress(self, now: float, behaviour: str) -> None:
        if now - self._last_progress < self.p["progress_log_period"]:
            return
        self._last_progress = now
        found = self.model.found_objects()
        self.log.info(f"explorer: {now - (self.started or now):.0f} s, camera coverage "
                      f"{100 * self.model.camera_coverage():.0f} %, {len(found)} objects found "
                      f"({', '.join(f'{o.cls} {o.number}' for o in found) or 'none'}), active: {behaviour}")

    def _found(self, obj: TrackedObject) -> None:
        self.log.info(f"explorer: {found_text(obj)}")
        self._on_found(obj)

    # ----------------------------------------------------------------- changes and reports

    def reconfigure(self, changes: Dict[str, Any]) -> None:
        """Live parameter changes (dynamic_reconfigure): they take effect from the next cycle."""
        self.log.info("explorer: parameters changed: " + ", ".join(
            f"{name} {self.p[name]} -> {value}" for name, value in sorted(changes.items())))
        self.p.update(changes)
        self.model.config = replace(self.model.config, blobs=blob_config(self.p),
                                    detection_range=self.p["detection_range"])
        self.arbiter.reconfigure(behaviour_config(self.p))

    @property
    def explore(self) -> Optional[Explore]:
        """The arbiter's Explore behaviour (None in an arbiter built without one)."""
        return next((b for b in self.arbiter.behaviours if isinstance(b, Explore)), None)

    @property
    def unreached(self) -> List:
        return list(self.explore.unreached) if self.explore is not None else []

    def report_data(self, now: float, errors: Optional[Dict[str, Any]] = None) -> Dict[str, Any]:
        """The report as it stands at ``now`` (s), not written (see minitask5.explorer.report)."""
        return report_data(self.model, self.finished, self._elapsed(now), self.returned_home, errors, self.unreached)

    def write_report(self, path: Path, now: float, errors: Optional[Dict[str, Any]] = None) -> Dict[str, Any]:
        """Write the report as it stands at ``now`` (s) to ``path`` (JSON, PNG and map beside it, and what the
        explorer knew as ``<stem>_state.npz``, each atomically; see minitask5.explorer.report and .state); returns
        it. ``errors``: the failed cycles (minitask5.guard)."""
        report = write_report(self.model, path, self.finished, self._elapsed(now), self.returned_home, errors,
                              self.unreached)
        kept_out = self.explore.given_up.kept_out(now) if self.explore is not None else Blacklist()
        write_atomic(path.with_name(f"{path.stem}_state.npz"), state_bytes(self.model, self.pose, kept_out))
        return report

    def _elapsed(self, now: float) -> float:
        """Seconds since the mission started at ``now`` (0 before it has)."""
        return now - self.started if self.started is not None else 0.0


def found_text(obj: TrackedObject) -> str:
    """The announcement of a found object (the log line and the ~found message)."""
    return f"Found {obj.cls} object {obj.number} at ({obj.x:.2f}, {obj.y:.2f})"


def summary_lines(report: Dict[str, Any]) -> List[str]:
    """The end-of-mission summary for the log: how it ended, what was found, what was left."""
    lines = [f"explorer: mission over ({report['finished']}) after {report['elapsed_s']:.0f} s, "
             f"{report['path_length_m']:.1f} m driven, camera coverage {100 * report['camera_coverage']:.0f} %"]
    lines += [f"  {o['class']} object {o['number']} at ({o['x']:.2f}, {o['y']:.2f})" for o in report["objects"]]
    if not report["objects"]:
        lines.append("  no objects found")
    lines += [f"  unreached: {u['kind']} at ({u['x']:.2f}, {u['y']:.2f}), {u['area_m2']:.1f} m^2 ({u['why']})"
              for u in report["unreached"]]
    return lines
