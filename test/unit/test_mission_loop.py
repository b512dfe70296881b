"""The ROS-free mission loop (explorer/mission.py): the checks that hold the robot still, the lifecycle, the
safety filter, and its logger; stepped here with the simulator core's scans and images, no roscore."""
import numpy as np

from minitask5.explorer.behaviours import Command
from minitask5.explorer.mission import CycleInput, ImageInput, Mission, PlacedScan, ScanInput, summary_lines
from minitask5.explorer.settings import EXPLORER_PARAMS
from minitask5.logs import ThrottledLog
from minitask5.perception.camera_model import CameraPose, Intrinsics
from minitask5.robot import WAFFLE
from minitask5.scan import classify_scan
from minitask5.sim.camera import CameraConfig
from minitask5.sim.simulator import SimConfig, Simulator
from minitask5.world import open_world


class Recorder:
    """A Log that keeps every line, with its level."""

    def __init__(self):
        self.lines = []

    def info(self, text, every=0.0):
        self.lines.append(("info", text))

    def warn(self, text, every=0.0):
        self.lines.append(("warn", text))

    def error(self, text, every=0.0):
        self.lines.append(("error", text))

    def said(self, part):
        return any(part in text for _, text in self.lines)


def params(**changes):
    p = {spec.name: spec.default for spec in EXPLORER_PARAMS}
    p.update(changes)
    return p


class SimInputs:
    """Cycle inputs from the simulator core: the true pose, a placed scan and a camera image every cycle."""

    def __init__(self, seed=2, pose=(1.0, 1.2, -1.57)):
        camera = CameraConfig(noise_std=4.0)  # as config/sim.yaml: no two frames alike, none a repeat
        self.sim = Simulator(open_world("comp4034_training"), SimConfig(camera=camera, seed=seed))
        self.sim.body.x, self.sim.body.y, self.sim.body.yaw = pose
        self.intrinsics = Intrinsics.from_fov(640, 480, WAFFLE.camera_hfov)

    def cycle(self, now, goal_state="idle", image=True):
        cfg = self.sim.config.laser
        points = classify_scan(self.sim.scan(), cfg.angle_min, cfg.angle_increment, cfg.range_min, cfg.range_max)
        body = self.sim.body
        cx, cy, cyaw = self.sim.sensor_pose(WAFFLE.camera_xyz)
        camera = ImageInput(self.sim.image(), self.intrinsics, CameraPose(cx, cy, cyaw, WAFFLE.camera_height))
        return CycleInput(now=now, pose=(body.x, body.y, body.yaw), scan=ScanInput(points, cfg.range_max, 0.05),
                          placed=PlacedScan(self.sim.sensor_pose(WAFFLE.scan_xyz), points, None, now),
                          image=camera if image else None, goal_state=goal_state)


def test_without_a_pose_or_a_scan_the_mission_waits_and_says_what_for():
    log = Recorder()
    mission = Mission(params(), log)
    out = mission.step(CycleInput(now=0.0))
    assert out.command.drive is None and out.command.goal is None and not out.over
    assert log.said("waiting for the robot's pose") and mission.started is None
    out = mission.step(CycleInput(now=0.1, pose=(0.0, 0.0, 0.0), scan_problem="all 360 ranges are no return"))
    assert out.command.drive == (0.0, 0.0)  # never drive blind
    assert log.said("unusable scan (all 360 ranges are no return); waiting for a good one")


def test_a_stale_scan_or_a_pause_is_a_hold_still_that_stops_the_robot_and_cancels_the_goal():
    inputs = SimInputs()
    log = Recorder()
    mission = Mission(params(), log)
    first = mission.step(inputs.cycle(0.0))
    assert first.behaviour not in (None, "hold still") and mission.started == 0.0
    assert log.said("mission started in frame map")
    active = mission.arbiter.active
    stale = inputs.cycle(0.1)
    stale.scan.age = 5.0
    out = mission.step(stale)
    assert out.command.drive == (0.0, 0.0) and out.command.cancel and out.behaviour == "hold still"
    assert log.said("is 5.0 s old: stopped until a fresh one")
    assert mission.arbiter.active is active  # a hold is no takeover: nothing was suppressed
    mission.paused = True
    out = mission.step(inputs.cycle(0.2))
    assert out.command.cancel and out.behaviour == "hold still"
    mission.paused = False
    assert mission.step(inputs.cycle(0.3)).behaviour not in (None, "hold still")


def test_the_mission_maps_finds_and_announces_and_ends_at_its_time_limit_with_a_report(tmp_path):
    inputs = SimInputs()
    log, found = Recorder(), []
    mission = Mission(params(time_limit=1.0, return_home=False), log, on_found=found.append)
    outs = [mission.step(inputs.cycle(0.1 * i)) for i in range(12)]
    assert [o.label for o in found] == ["red object 1"] and log.said("Found red object 1 at")
    assert any(o.command.goal is not None or o.command.drive is not None for o in outs)
    ended = [o for o in outs if o.finished]
    assert [o.finished for o in ended] == ["time_limit"] and ended[0].over
    assert ended[0].command.drive == (0.0, 0.0) and ended[0].command.cancel
    assert mission.step(inputs.cycle(1.3)).over  # over stays over
    report = mission.write_report(tmp_path / "report.json", 1.2)
    assert report["finished"] == "time_limit" and [o["class"] for o in report["objects"]] == ["red"]
    assert (tmp_path / "report.png").exists()
    assert summary_lines(report)[0].startswith("explorer: mission over (time_limit) after 1 s")


def test_with_return_home_the_mission_drives_back_to_its_start_then_is_over():
    inputs = SimInputs()
    log = Recorder()
    mission = Mission(params(time_limit=0.5, return_home=True, return_timeout=30.0), log)
    home = next(o for o in (mission.step(inputs.cycle(0.1 * i)) for i in range(7)) if o.finished)
    assert not home.over and home.command.goal == mission.start_pose and log.said("returning to the start pose")
    assert not mission.step(inputs.cycle(1.0, goal_state="active")).over
    last = mission.step(inputs.cycle(2.0, goal_state="succeeded"))
    assert last.over and mission.returned_home and log.said("back at the start pose")


def test_direct_drives_go_through_the_safety_filter():
    inputs = SimInputs(pose=(1.9, 2.925, 0.0))  # a can 0.39 m ahead of the laser
    mission = Mission(params(), Recorder())
    mission.step(inputs.cycle(0.0))
    ahead = mission.arbiter.behaviours[0]
    mission.arbiter.step = lambda ctx: (Command(drive=(0.2, 0.0)), ahead)  # a behaviour that drives on
    assert mission.step(inputs.cycle(0.1)).command.drive == (0.0, 0.0)  # the body would touch the can


def test_throttled_log_throttles_per_call_site_on_its_clock():
    said, clock = [], [0.0]
    log = ThrottledLog(said.append, said.append, said.append, lambda: clock[0])
    for t in np.arange(0.0, 3.0, 0.5):
        clock[0] = float(t)
        log.warn(f"a {t}", every=2.0)
        log.warn(f"b {t}", every=2.0)  # another line: throttled on its own
        log.info(f"c {t}")
    assert [s for s in said if s[0] == "a"] == ["a 0.0", "a 2.0"]
    assert [s for s in said if s[0] == "b"] == ["b 0.0", "b 2.0"]
    assert len([s for s in said if s[0] == "c"]) == 6
