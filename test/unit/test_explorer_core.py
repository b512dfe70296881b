"""The explorer's arbiter and behaviours, and its world model, without ROS."""
import math

import numpy as np
import pytest

from minitask5.common.geometry import wrap_angle
from minitask5.explorer.behaviours import ESCAPE_HOLD, Arbiter, BehaviourConfig, Context, Explore, default_behaviours
from minitask5.explorer.model import ModelConfig, ObjectInView, Target, WorldModel
from minitask5.mapping.blacklist import Blacklist
from minitask5.mapping.occupancy import GridConfig
from minitask5.perception.camera_model import CameraPose, Intrinsics
from minitask5.robot import WAFFLE
from minitask5.scan import classify_scan
from minitask5.sim.simulator import SimConfig, Simulator
from minitask5.world import open_world, parse_world


def context(now=0.0, front=3.0, tile=False, objects=(), goal_state="idle", targets=None, back=3.0, x=0.0):
    """A cycle's view with the robot at (``x``, 0) facing +x (a tile ahead triggers only while ``x`` grows)."""
    found = [Target(2.0, 0.0, 0.0, "frontier", 1.0)] if targets is None else targets
    return Context(now=now, pose=(x, 0.0, 0.0), front_range=front, back_range=back, left_space=2.0,
                   right_space=1.0, tile_ahead=tile, tile_side=1.0, objects=list(objects), goal_state=goal_state,
                   targets=lambda blacklist: [t for t in found if (t.x, t.y) not in blacklist], map_updated_at=now)


def arbiter():
    return Arbiter(default_behaviours(BehaviourConfig(), lambda text: None))


RED = ObjectInView("red", 0.2, 2.0, 2.0, 0.4, known=False)


def test_obstacle_beats_everything():
    arb = arbiter()
    command, behaviour = arb.step(context(front=0.2, tile=True, objects=[RED]))
    assert behaviour.name == "avoid obstacle"
    assert command.drive is not None and command.drive[0] <= 0.0 and command.cancel


def test_explore_sends_one_goal_and_keeps_it_while_active():
    arb = arbiter()
    command, behaviour = arb.step(context())
    assert behaviour.name == "explore" and command.goal == (2.0, 0.0, 0.0)
    command, _ = arb.step(context(now=0.1, goal_state="active"))
    assert command.goal is None and not command.cancel  # no run-then-cancel: the goal stays


def test_a_tile_ahead_preempts_an_active_goal_and_explore_resumes_after():
    arb = arbiter()
    arb.step(context())
    command, behaviour = arb.step(context(now=0.1, tile=True, goal_state="active", x=0.02))  # driving onto it
    assert behaviour.name == "avoid blue tile" and command.cancel and command.drive[1] != 0.0
    command, behaviour = arb.step(context(now=0.2, goal_state="idle"))
    assert behaviour.name == "explore" and command.goal is not None  # re-sent after the suppression


@pytest.mark.parametrize("interruption", ["hold", "takeover"])
def test_a_goal_aborted_in_a_cycle_explore_does_not_act_in_counts_as_failed(interruption):
    """move_base gives a goal's outcome once: aborted during a hold (a stale scan) or in the cycle a higher
    behaviour took over, it still counts, and the goal is not sent again as if merely dropped."""
    logs = []
    arb = Arbiter(default_behaviours(BehaviourConfig(), logs.append))
    targets = [Target(2.0, 0.0, 0.0, "frontier", 1.0), Target(0.0, 2.0, 0.0, "frontier", 0.5)]
    command, _ = arb.step(context(targets=targets))
    assert command.goal == (2.0, 0.0, 0.0)
    aborted = context(now=0.1, goal_state="aborted", targets=targets, front=3.0 if interruption == "hold" else 0.2)
    if interruption == "hold":
        aborted.hold = "the latest scan is stale"
    arb.step(aborted)
    assert any("move_base aborted it: tried again in" in line for line in logs), logs
    command, behaviour = arb.step(context(now=0.2, targets=targets))
    assert behaviour.name == "explore" and command.goal == (0.0, 2.0, 0.0)  # the other frontier, not a re-send


def test_a_tile_ahead_with_no_room_to_turn_backs_off_or_takes_a_way_out():
    arb = arbiter()
    ctx = context(tile=True)
    ctx.turn_room = lambda angle: (False, True)  # tiles lie left (tile_side 1): away is right, and it has room
    assert arb.step(ctx)[0].drive == (0.0, -0.8)
    ctx.turn_room = lambda angle: (True, False)  # only the way toward the tile has room: that way, on the spot
    assert arb.step(ctx)[0].drive == (0.0, 0.8)
    ctx.turn_room = lambda angle: (False, False)  # beside a tile and a wall: back straight off
    assert arb.step(ctx)[0].drive == (-0.05, 0.0)
    ctx.drive_ok = lambda v, w: False
    ctx.escape = lambda: (-0.05, 0.3)
    command = arb.step(ctx)[0]
    assert command.drive == (-0.05, 0.3) and command.escaping


def test_a_tile_ahead_that_turning_does_not_clear_is_left_along_the_way_it_came():
    """test_drift's own-localiser mission: tiles placed round the robot from a drifting pose kept one ahead
    whichever way it turned; 'avoid blue tile' turned on the spot for 100 s and the mission ended 'stuck'."""
    arb = arbiter()
    for t in np.arange(0.0, 12.0, 0.5):
        ctx = context(now=t, tile=True)
        ctx.escape = lambda: (-0.05, 0.1)
        command, behaviour = arb.step(ctx)
        assert behaviour.name == "avoid blue tile"
        assert (command.drive == (-0.05, 0.1)) == (t >= 10.0), (t, command.drive)


def test_a_tile_ahead_of_a_robot_turning_on_the_spot_does_not_trigger_but_one_it_drives_onto_does():
    """generated_6 seed 2: the navigator turned the robot on the spot toward its path between two tiles, the strip
    ahead swept over a tile 0.4 m off, 'avoid blue tile' turned it back, and the two alternated for 120 s."""
    arb = arbiter()
    arb.step(context(now=0.0, goal_state="idle"))
    for t in np.arange(0.1, 3.0, 0.1):  # turning on the spot (the pose's yaw is not what counts: x stays)
        assert arb.step(context(now=t, tile=True, goal_state="active"))[1].name == "explore"
    command, behaviour = arb.step(context(now=3.0, tile=True, goal_state="active", x=0.02))
    assert behaviour.name == "avoid blue tile" and command.cancel
    for t in np.arange(3.1, 4.0, 0.1):  # turning away, standing: it holds while the tile stays ahead
        assert arb.step(context(now=t, tile=True, x=0.02))[1].name == "avoid blue tile"
    assert arb.step(context(now=4.0, x=0.02))[1].name == "explore"


def test_a_behaviour_below_the_chosen_one_judges_the_last_cycles_motion_not_the_skipped_cycles():
    """Avoid blue tile is not asked while avoid obstacle holds control: once asked again, the robot that drove
    0.2 m in those cycles and now turns on the spot must not count as driving onto the tile ahead."""
    arb = arbiter()
    arb.step(context(now=0.0, goal_state="active"))
    for i in range(1, 11):  # the obstacle ahead holds control while the body moves 2 cm a cycle
        assert arb.step(context(now=0.1 * i, front=0.2, x=0.02 * i, goal_state="active"))[1].name == "avoid obstacle"
    _, behaviour = arb.step(context(now=1.1, tile=True, x=0.2, goal_state="active"))  # clear; turning on the spot
    assert behaviour.name == "explore"
    assert arb.step(context(now=1.2, tile=True, x=0.22, goal_state="active"))[1].name == "avoid blue tile"


def test_repeated_tile_triggers_turn_all_the_way_round():
    arb = arbiter()
    t = 0.0
    for _ in range(3):
        arb.step(context(now=t - 0.1, x=t - 0.02))
        arb.step(context(now=t, tile=True, x=t))  # driving onto it
        arb.step(context(now=t + 0.1, x=t))
        t += 1.0
    _, behaviour = arb.step(context(now=t + 0.5))
    assert behaviour.name == "avoid blue tile"  # still turning round, though nothing is ahead now


def test_red_beats_green_and_an_object_is_approached_once():
    arb = Arbiter(default_behaviours(BehaviourConfig(approach_found_objects=True), lambda text: None))
    green = ObjectInView("green", -0.3, 2.5, 2.0, -0.8, known=False)
    command, behaviour = arb.step(context(objects=[green, RED]))
    assert behaviour.name == "red object" and command.drive[0] > 0 and command.drive[1] > 0
    near = ObjectInView("red", 0.0, 0.45, 2.0, 0.4, known=True)
    command, behaviour = arb.step(context(now=0.1, objects=[near], front=0.45))
    assert command.drive == (0.0, 0.0)  # stopped at stop_distance
    _, behaviour = arb.step(context(now=0.2, objects=[near], front=0.45))
    assert behaviour.name == "explore"  # the same object is not approached again


def test_the_approach_ends_when_the_object_is_announced_and_exploring_resumes():
    arb = arbiter()
    far = ObjectInView("red", 0.3, 2.5, 2.0, 0.8, known=False)
    command, behaviour = arb.step(context(objects=[far]))
    assert behaviour.name == "red object" and command.drive[0] > 0  # steering onto it while it is new
    announced = ObjectInView("red", 0.25, 2.4, 2.05, 0.78, known=True)
    _, behaviour = arb.step(context(now=0.1, objects=[announced]))
    assert behaviour.name == "explore"  # found 2.4 m away: no need to drive on to stop_distance
    _, behaviour = arb.step(context(now=0.2, objects=[ObjectInView("red", 0.2, 2.3, 2.0, 0.8, known=False)]))
    assert behaviour.name == "explore"  # blobs where an approach ended are not approached again


def test_a_failed_goal_waits_while_others_are_left_and_the_mission_ends_when_nothing_is_left():
    arb = arbiter()
    targets = [Target(2.0, 0.0, 0.0, "frontier", 1.0), Target(0.0, 3.0, 1.57, "unseen", 2.0)]
    command, _ = arb.step(context(targets=targets))
    assert command.goal[:2] == (2.0, 0.0)
    command, _ = arb.step(context(now=1.0, goal_state="aborted", targets=targets))
    assert command.goal[:2] == (0.0, 3.0)  # the failed one waits: another target first
    command, _ = arb.step(context(now=2.0, goal_state="active", targets=[targets[1]]))
    assert command.goal is None and command.done is None  # driving to it
    command, _ = arb.step(context(now=4.0, goal_state="succeeded", targets=[]))  # (2, 0) gone: seen meanwhile
    assert command.goal is None and command.done is None
    command, _ = arb.step(context(now=7.5, goal_state="idle", targets=[]))
    assert command.done == "explored" and arb.behaviours[-1].unreached == []


def test_a_goal_that_fails_is_tried_again_with_back_off_then_given_up_and_the_mission_ends_unreachable():

    messages = []
    explore = Explore(BehaviourConfig(goal_retries=2, goal_retry_after=60.0), messages.append)
    there = Target(2.0, 0.0, 0.0, "frontier", 1.0, gain_m2=3.0)
    elsewhere = Target(0.0, 3.0, 1.57, "unseen", 2.0)
    assert explore.act(context(now=0.0, targets=[there, elsewhere])).goal[:2] == (2.0, 0.0)
    assert explore.act(context(now=1.0, goal_state="aborted", targets=[there, elsewhere])).goal[:2] == (0.0, 3.0)
    assert any("tried again in 60 s" in m for m in messages)
    # the other target is still being driven to at 61 s: the back-off is over, the first is better again
    command = explore.act(context(now=62.0, goal_state="aborted", targets=[there, elsewhere]))
    assert command.goal[:2] == (2.0, 0.0)  # (0, 3) failed in turn; (2, 0) is back after its 60 s
    command = explore.act(context(now=63.0, goal_state="aborted", targets=[there, elsewhere]))
    assert command.goal[:2] == (2.0, 0.0)  # second failure: 120 s of back-off, but nothing else is left
    assert any("trying the goals given up for a while again" in m for m in messages)
    for now in (64.0, 65.0):  # (0, 3) comes back once more, then (2, 0) fails a third time: for good
        command = explore.act(context(now=now, goal_state="aborted", targets=[there, elsewhere]))
    assert any("(2.00, 0.00): move_base aborted it: given up after 3 tries" in m for m in messages), messages
    for now in range(66, 90):
        command = explore.act(context(now=float(now), goal_state="aborted", targets=[there, elsewhere]))
        if command.done:
            break
    assert command.done == "unreachable"
    assert [(u.x, u.y, u.area_m2, u.why) for u in explore.unreached] == [(2.0, 0.0, 3.0, "move_base aborted it")] \
        or (2.0, 0.0, 3.0, "move_base aborted it") in [(u.x, u.y, u.area_m2, u.why) for u in explore.unreached]


def test_given_up_goals_come_back_after_a_doubling_back_off_then_stay_out():
    from minitask5.explorer.giveup import GivenUp, RetryConfig

    given_up = GivenUp(RetryConfig(tolerance=0.4, retries=2, retry_after=10.0))
    given_up.visit(5.0, 5.0)
    assert given_up.fail(1.0, 1.0, "aborted", now=0.0).retry_at == 10.0
    assert (1.0, 1.0) in given_up.kept_out(5.0) and (1.0, 1.0) not in given_up.kept_out(10.0)
    assert given_up.fail(1.1, 1.0, "stalled", now=12.0).retry_at == 32.0  # the same goal: 20 s now
    assert given_up.retry_now(15.0) and (1.0, 1.0) not in given_up.kept_out(15.0)
    entry = given_up.fail(1.0, 1.1, "aborted again", now=16.0)
    assert entry.failures == 3 and entry.retry_at == float("inf") and not given_up.retry_now(17.0)
    assert given_up.reason_at(1.0, 1.0) == "aborted again" and (5.0, 5.0) in given_up.kept_out(1e9)


def test_model_maps_sees_and_finds_a_hydrant_in_the_simulated_training_world():
    world = open_world("comp4034_training")
    sim = Simulator(world, SimConfig(seed=2))
    found = []
    model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(-3, -5, 7, 5))), on_found=found.append)
    cfg = sim.config.laser
    intrinsics = Intrinsics.from_fov(640, 480, WAFFLE.camera_hfov)
    sim.body.x, sim.body.y, sim.body.yaw = 1.0, 1.2, -1.57  # facing the first hydrant, 1.4 m away
    for step in range(4):
        scan = classify_scan(sim.scan(), cfg.angle_min, cfg.angle_increment, cfg.range_min, cfg.range_max)
        model.add_scan(sim.sensor_pose(WAFFLE.scan_xyz), scan)
        cx, cy, cyaw = sim.sensor_pose(WAFFLE.camera_xyz)
        model.add_image(sim.image(), intrinsics, CameraPose(cx, cy, cyaw, WAFFLE.camera_height), now=step * 0.1)
    assert [o.label for o in found] == ["red object 1"]
    assert math.hypot(found[0].x - 1.026, found[0].y + 0.236) < 0.2
    assert model.coverage.seen.sum() > 100 and model.keepout.mask().sum() > 0  # it also saw tiles
    targets = model.targets((1.0, 1.2, -1.57), blacklist=Blacklist())
    assert targets and all(np.isfinite(t.score) for t in targets)
    rows, cols = np.nonzero(model.keepout.mask())
    west = int(np.argmin(cols))  # the westmost tile cell: approach it from the west
    tx, ty = model.grid.geometry.center_of(int(rows[west]), int(cols[west]))
    inside = [t for t in world.tiles if abs(tx - t.center[0]) <= 0.3 and abs(ty - t.center[1]) <= 0.3]
    assert inside, (tx, ty)  # keepout cells lie on true tiles
    front = WAFFLE.footprint_center_x + WAFFLE.length / 2
    assert model.tile_ahead((tx - front - 0.15, ty, 0.0))  # 0.15 m ahead of the bumper
    assert not model.tile_ahead((tx - front - 0.6, ty, 0.0))  # 0.6 m short of it
    assert not model.tile_ahead((tx - 0.1, ty, math.pi))  # facing away from it


def test_two_hydrants_a_metre_apart_are_two_objects_each_where_it_stands():
    # hard_17's pair: red 1 found alone (the other hidden behind it), then both in every image; each blob
    # of the second lay within 1.0 m (association_radius + found_margin) of red 1, and its sightings were
    # averaged into red 1, between the two
    hydrant = {"kind": "red", "shape": "cylinder", "radius": 0.15, "height": 0.7}
    world = parse_world({"name": "pair", "robot": {"pose": [0, 0, 0]}, "obstacles": [], "tiles": [], "objects": [
        dict(hydrant, id="a", center=[2.0, 0.0]), dict(hydrant, id="b", center=[2.0, 0.95])]})
    sim = Simulator(world, SimConfig(seed=1))
    found = []
    model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(-2, -3, 4, 3))), on_found=found.append)
    cfg = sim.config.laser
    intrinsics = Intrinsics.from_fov(640, 480, WAFFLE.camera_hfov)
    for step, pose in enumerate([(2.0, -1.2, math.pi / 2)] * 3 + [(0.0, 0.45, 0.0)] * 6):
        sim.body.x, sim.body.y, sim.body.yaw = pose
        scan = classify_scan(sim.scan(), cfg.angle_min, cfg.angle_increment, cfg.range_min, cfg.range_max)
        model.add_scan(sim.sensor_pose(WAFFLE.scan_xyz), scan)
        cx, cy, cyaw = sim.sensor_pose(WAFFLE.camera_xyz)
        model.add_image(sim.image(), intrinsics, CameraPose(cx, cy, cyaw, WAFFLE.camera_height), now=step * 0.1)
        if step == 2:
            assert [o.label for o in found] == ["red object 1"]
    assert [o.label for o in found] == ["red object 1", "red object 2"]
    for obj, (x, y) in zip(found, [(2.0, 0.0), (2.0, 0.95)]):
        assert math.hypot(obj.x - x, obj.y - y) < 0.1, (obj.label, obj.x, obj.y)


def test_a_box_whose_middle_a_hydrant_hides_is_one_box():
    # passages_6 on the real move_base: from the spawn a hydrant hid the middle of a box 1.2 m behind it; a
    # sliver showed on each side, each placed 0.3 m off by its floor row, and the box was reported twice
    world = parse_world({"name": "behind", "robot": {"pose": [1.184, 6.613, -0.717]}, "obstacles": [], "tiles": [],
                         "objects": [{"id": "h", "kind": "red", "shape": "cylinder", "center": [2.366, 4.555],
                                      "radius": 0.15, "height": 0.7},
                                     {"id": "g", "kind": "green", "shape": "box", "center": [3.069, 3.36],
                                      "size": [0.5, 0.5], "yaw": 0.729, "height": 1.0}]})
    sim = Simulator(world, SimConfig(seed=1))
    found = []
    model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(-1, 1, 6, 9)), detection_range=4.0),
                       on_found=found.append)
    cfg = sim.config.laser
    intrinsics = Intrinsics.from_fov(640, 480, WAFFLE.camera_hfov)
    sim.body.x, sim.body.y, sim.body.yaw = 1.29, 6.521, -0.9  # 0.14 m on from the spawn: slivers 3.36, 3.46 m off
    for step in range(6):
        scan = classify_scan(sim.scan(), cfg.angle_min, cfg.angle_increment, cfg.range_min, cfg.range_max)
        model.add_scan(sim.sensor_pose(WAFFLE.scan_xyz), scan)
        cx, cy, cyaw = sim.sensor_pose(WAFFLE.camera_xyz)
        model.add_image(sim.image(), intrinsics, CameraPose(cx, cy, cyaw, WAFFLE.camera_height), now=step * 0.1)
    assert sorted(o.label for o in found) == ["green object 1", "red object 1"]


def test_a_goal_that_never_ends_is_cancelled_and_blacklisted():
    arb = arbiter()
    targets = [Target(2.0, 0.0, 0.0, "frontier", 1.0), Target(0.0, 3.0, 1.57, "unseen", 2.0)]
    arb.step(context(targets=targets))
    for now in range(5, 91, 5):  # the robot keeps driving (no stall) but never gets there
        ctx = context(now=float(now), goal_state="active", targets=targets)
        ctx.path_length = 0.2 * now
        command, _ = arb.step(ctx)
        assert command.goal is None and not command.cancel
    ctx = context(now=91.0, goal_state="active", targets=targets)
    ctx.path_length = 18.2
    command, _ = arb.step(ctx)
    assert command.cancel  # a hung move_base does not hold the mission
    command, _ = arb.step(context(now=91.1, goal_state="idle", targets=targets))
    assert command.goal[:2] == (0.0, 3.0)


def test_direct_turns_never_swing_the_body_onto_a_tile():
    from minitask5.sim.collision import OrientedBoxes, rectangle_overlaps_boxes
    from minitask5.sim.drive import integrate_pose

    model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(-2, -2, 2, 2))))
    geometry = model.grid.geometry
    rows, cols = np.mgrid[0:geometry.height, 0:geometry.width]
    centres = geometry.centers_of(rows.ravel(), cols.ravel()).reshape(geometry.height, geometry.width, 2)
    tile = (np.abs(centres[..., 0] + 0.25) <= 0.25) & (np.abs(centres[..., 1] - 0.46) <= 0.25)  # behind-left
    model.keepout.hits[tile] = 10
    box = OrientedBoxes.from_corners(np.array([[[-0.5, 0.21], [0.0, 0.21], [0.0, 0.71], [-0.5, 0.71]]]))
    half = np.array([WAFFLE.length / 2, WAFFLE.width / 2])
    pose, turned = (0.0, 0.0, 0.0), 0.0
    for _ in range(100):  # keep asking to turn right, as avoid-tile would, for 10 s
        v, w = model.safety.safe_drive(pose, 0.0, -0.8)
        pose = integrate_pose(*pose, v, w, 0.1)
        turned += w * 0.1
        centre = np.array([pose[0] + WAFFLE.footprint_center_x * math.cos(pose[2]),
                           pose[1] + WAFFLE.footprint_center_x * math.sin(pose[2])])
        assert not rectangle_overlaps_boxes(centre, half, pose[2], box).any(), pose
    assert turned > 0.5  # it got round the other way instead of freezing
    assert model.safety.safe_drive((0.0, 0.0, 0.0), 0.2, 0.0)[0] > 0  # driving away is fine


def test_a_target_that_keeps_being_interrupted_is_given_up_after_goal_timeout():
    arb = Arbiter(default_behaviours(BehaviourConfig(goal_max_interruptions=10 ** 6), lambda text: None))
    targets = [Target(2.0, 0.0, 0.0, "frontier", 1.0), Target(0.0, 3.0, 1.57, "unseen", 2.0)]
    t, sent = 0.0, []
    while t < 120.0:
        command, behaviour = arb.step(context(now=t, goal_state="active" if sent else "idle", targets=targets,
                                              tile=(int(t) % 10 == 5), x=0.02 * t))  # a tile every 10 s
        if command.goal is not None:
            sent.append((t, command.goal[:2]))
        t += 0.5
    assert sent[0][1] == (2.0, 0.0) and any(goal == (0.0, 3.0) for _, goal in sent)
    assert max(when for when, goal in sent if goal == (2.0, 0.0)) < 95.0


def test_a_far_goal_may_stay_active_as_long_as_its_path_takes_at_goal_min_speed():
    """A 14 m goal under a slow planner (move_base with DWA at the end of a mission): cancelled after goal_timeout
    (90 s) short of it, it is now kept 140 s while the robot drives; a near one keeps goal_timeout."""
    far = [Target(14.0, 0.0, 0.0, "frontier", 14.0, 14.0), Target(0.0, 3.0, 1.57, "unseen", 20.0, 3.0)]

    def given_up_at(config, targets, speed):
        """When the second target is sent while the robot drives on toward the first at ``speed`` m/s."""
        sent = _run(Arbiter(default_behaviours(config, lambda text: None)), 160.0, targets,
                    pose=lambda t: (speed * t, 0.0, 0.0), driven=lambda t: speed * t)
        return next((when for when, goal in sent if goal == (0.0, 3.0)), None)

    assert 139.0 <= given_up_at(BehaviourConfig(), far, 0.09) <= 142.0
    assert 89.0 <= given_up_at(BehaviourConfig(goal_min_speed=0.0), far, 0.09) <= 92.0
    near = [Target(2.0, 0.0, 0.0, "frontier", 1.0, 2.0), Target(0.0, 3.0, 1.57, "unseen", 20.0, 3.0)]
    assert 89.0 <= given_up_at(BehaviourConfig(), near, 0.01) <= 92.0


def _run(arb, seconds, targets, front=lambda t: 3.0, goal_state=lambda t, sent: "active" if sent else "idle",
         pose=lambda t: (0.0, 0.0, 0.0), driven=lambda t: 0.0):
    """Steps ``arb`` every 0.5 s (``driven``: the path length, m, at t); returns the goals sent as (time, (x, y))."""
    t, sent = 0.0, []
    while t < seconds:
        ctx = context(now=t, goal_state=goal_state(t, sent), targets=targets, front=front(t))
        ctx.pose, ctx.path_length = pose(t), driven(t)
        command, _ = arb.step(ctx)
        if command.goal is not None:
            sent.append((t, command.goal[:2]))
        t += 0.5
    return sent


TIGHT = [Target(2.0, 0.0, 0.0, "frontier", 1.0), Target(0.0, 3.0, 1.57, "unseen", 2.0)]


def blocked_every_3_s(t):
    return 0.2 if int(t * 2) % 6 == 5 else 3.0  # a moment too close to something, every 3 s


def test_a_target_interrupted_again_and_again_without_getting_nearer_is_given_up():
    logs = []
    arb = Arbiter(default_behaviours(BehaviourConfig(goal_max_interruptions=3, goal_retries=0), logs.append))
    sent = _run(arb, 60.0, TIGHT, front=blocked_every_3_s)
    tight = [when for when, goal in sent if goal == (2.0, 0.0)]
    assert len(tight) == 3 and tight[-1] < 15.0  # first send + 2 re-sends; the 3rd interruption gives up
    assert sent[-1][1] == (0.0, 3.0)
    assert any("(2.00, 0.00): interrupted 3 times without getting nearer: given up" in line for line in logs), logs


def test_interruptions_while_the_robot_gets_nearer_or_drops_from_outside_do_not_give_a_target_up():
    arb = Arbiter(default_behaviours(BehaviourConfig(goal_max_interruptions=3), lambda text: None))
    # driving at 0.1 m/s towards the target between the interruptions: each re-send is 0.3 m nearer
    sent = _run(arb, 12.0, TIGHT, front=blocked_every_3_s, pose=lambda t: (0.1 * t, 0.0, 0.0))
    assert [goal for _, goal in sent] == [(2.0, 0.0)] * len(sent) and len(sent) >= 4
    arb = Arbiter(default_behaviours(BehaviourConfig(goal_max_interruptions=3), lambda text: None))

    def dropped_every_3_s(t, sent):  # a pause, a stale scan, a navigator restart: the goal reads idle
        return "idle" if not sent or int(t * 2) % 6 == 5 else "active"

    sent = _run(arb, 20.0, TIGHT, goal_state=dropped_every_3_s)
    assert all(goal == (2.0, 0.0) for _, goal in sent) and len(sent) >= 6


def test_direct_drives_stop_short_of_a_spot_where_a_tile_would_block_turning():
    model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(-2, -2, 2, 2))))
    geometry = model.grid.geometry
    rows, cols = np.mgrid[0:geometry.height, 0:geometry.width]
    centres = geometry.centers_of(rows.ravel(), cols.ravel()).reshape(geometry.height, geometry.width, 2)
    model.keepout.hits[(np.abs(centres[..., 0] - 0.3) <= 0.25) & (np.abs(centres[..., 1] - 0.5) <= 0.25)] = 10
    assert model.safety.safe_drive((0.0, 0.0, 0.0), 0.2, 0.0)[0] == 0.0  # 0.2 m on, the tile is within turning reach
    assert model.safety.safe_drive((0.0, -0.5, 0.0), 0.2, 0.0)[0] > 0.0  # passing well clear of it
    assert model.safety.safe_drive((0.3, -0.05, math.pi / 2), -0.1, 0.0)[0] < 0.0  # backing away from it


def test_a_live_config_change_reaches_every_behaviour():
    arb = arbiter()
    assert arb.step(context(front=0.35))[1].name == "explore"  # 0.35 m ahead is outside 0.30 m
    arb.reconfigure(BehaviourConfig(obstacle_distance=0.4, approach_speed=0.1))
    assert arb.step(context(front=0.35))[1].name == "avoid obstacle"
    assert all(b.config.approach_speed == 0.1 for b in arb.behaviours)


def turning_context(now, yaw, front):
    ctx = context(now=now, front=front, goal_state="active")
    ctx.pose = (1.377, -2.181, yaw)
    return ctx


@pytest.mark.parametrize("on_turns", [False, True])
def test_a_turn_on_the_spot_past_a_wall_corner_is_no_obstacle_ahead(on_turns):
    """scenario_pocket seed 10: move_base turned the robot on the spot toward its path, the front sector swept
    over the L's jamb 0.27 m off, avoid obstacle turned it back the other way, and the two took turns for 26 s.
    A turn on the spot nears nothing; driving or standing with the return there still triggers."""
    arb = Arbiter(default_behaviours(BehaviourConfig(obstacle_on_turns=on_turns), lambda text: None))
    assert arb.step(turning_context(0.0, 0.0, 0.5))[1].name == "explore"
    names = [arb.step(turning_context(0.1 * k, 0.16 * k, 0.27))[1].name for k in range(1, 6)]
    assert names == ["avoid obstacle" if on_turns else "explore"] * 5
    arb = arbiter()
    arb.step(turning_context(0.0, 0.0, 0.5))
    assert arb.step(turning_context(0.1, 0.0, 0.27))[1].name == "avoid obstacle"  # standing
    arb = arbiter()
    arb.step(context(now=0.0, front=0.5, x=0.0))
    assert arb.step(context(now=0.1, front=0.27, x=0.02))[1].name == "avoid obstacle"  # driving on
    ctx = context(now=0.2, front=0.27, x=0.02)
    ctx.pose = (0.02, 0.0, 0.2)  # once avoiding, its own turn away holds it until clear
    assert arb.step(ctx)[1].name == "avoid obstacle"


def test_with_no_room_to_turn_the_robot_eases_back_before_turning():
    arb = arbiter()
    ctx = context(front=0.25)
    ctx.turn_room = lambda angle: (False, False)  # the body's corners would swing into something either way
    command, behaviour = arb.step(ctx)
    assert behaviour.name == "avoid obstacle" and command.drive[0] < 0.0 and command.drive[1] == 0.0
    ctx.turn_room = lambda angle: (False, True)  # left is freer (left_space 2 m) but only the right has room
    assert arb.step(ctx)[0].drive == (0.0, -0.8)
    ctx.turn_room = lambda angle: (True, True)
    assert arb.step(ctx)[0].drive == (0.0, -0.8)  # keeps its side: no dithering


def test_a_robot_that_can_neither_turn_nor_back_straight_takes_a_way_out():
    """The wedge of issue 15: a wall in front, no room to swing the body round, a tile behind that forbids
    backing straight off: it used to ask for a turn the safety filter stopped, for ever."""
    arb = arbiter()
    ctx = context(front=0.25)
    ctx.turn_room = lambda angle: (False, False)
    ctx.drive_ok = lambda v, w: False  # straight back is refused (a tile would end up in the turning circle)
    ctx.escape = lambda: (-0.05, 0.4)  # backing along the way it came
    command, behaviour = arb.step(ctx)
    assert behaviour.name == "avoid obstacle" and command.drive == (-0.05, 0.4) and command.escaping
    ctx.escape = lambda: None  # every way blocked: it asks for the turn and waits (the filter holds it)
    ctx.now = ESCAPE_HOLD  # once the way out it took has had its time
    assert arb.step(ctx)[0].drive[0] == 0.0


def test_a_way_out_goes_on_for_a_while_before_another_is_chosen():
    """hard_4 seed 3: in a door frame the ways out took turns cycle by cycle (back along the path, a short drive
    forward, a turn either way, the plain turn when its room check came and went) and the body dithered on the
    spot for 120 s until the mission ended `stuck`."""
    arb = arbiter()
    ways = iter([(-0.06, 0.3), (0.06, -0.12), (0.0, 0.5), (0.0, -0.5)] * 10)
    ctx = context(front=0.25)
    ctx.turn_room = lambda angle: (False, False)
    ctx.drive_ok = lambda v, w: False
    ctx.escape = lambda: next(ways)
    drives = []
    for step in range(15):
        ctx.now = 0.1 * step
        command, behaviour = arb.step(ctx)
        assert behaviour.name == "avoid obstacle" and command.escaping
        drives.append(command.drive)
    assert drives[:10] == [(-0.06, 0.3)] * 10 and drives[10:] == [(0.06, -0.12)] * 5
    arb.step(context(front=3.0))  # clear ahead: explore takes over, and the next avoidance starts afresh
    ctx.now = 1.6
    assert arb.step(ctx)[0].drive == (0.0, 0.5)


def test_the_way_out_backs_along_the_path_it_came_by_even_toward_a_tile():
    model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(-2, -2, 2, 2))))
    for i in range(20):  # it drove north-east up to the origin
        model.add_pose((-0.5 + 0.025 * i, -0.5 + 0.025 * i, math.pi / 4))
    model.add_pose((0.0, 0.0, math.pi / 4))
    model.laser_points = np.array([[0.25 + 0.02 * k, 0.25 - 0.02 * k] for k in range(-8, 9)])  # a wall ahead
    pose = (0.0, 0.0, math.pi / 4)
    v, w = model.safety.escape_command(pose)
    assert v < 0.0 and abs(w) < 0.2  # straight back the way it came, near enough
    xs, ys = np.meshgrid(np.linspace(-0.6, -0.3, 7), np.linspace(-0.1, 0.1, 5))  # a tile beside the way back
    model.keepout.add(np.stack([xs.ravel(), ys.ravel()], axis=1))
    assert not model.safety.drive_ok(pose, -0.05, 0.0) or model.safety.escape_command(pose) is not None
    assert model.safety.safe_drive(pose, v, w, escaping=True)[0] < 0.0  # the escape is only checked for its sweep
    # boxed in on every side: things all round the footprint, 4 cm off it
    x0, x1 = WAFFLE.footprint_center_x - WAFFLE.length / 2 - 0.04, WAFFLE.footprint_center_x + WAFFLE.length / 2 + 0.04
    half = WAFFLE.width / 2 + 0.04
    ring = [(x, y) for x in np.linspace(x0, x1, 30) for y in (-half, half)]
    ring += [(x, y) for x in (x0, x1) for y in np.linspace(-half, half, 30)]
    c, s = math.cos(pose[2]), math.sin(pose[2])
    model.laser_points = np.array([[c * x - s * y, s * x + c * y] for x, y in ring])
    assert model.safety.escape_command(pose) is None


def test_a_robot_too_near_things_for_the_safety_margin_turns_with_the_escapes():
    """scenario_retry: things 0.26-0.29 m from base_footprint all round (a tile's cells and a jamb) leave room to
    turn with the escape's 0.01 m margin but not the safety check's 0.03 m, nor to back off: 'avoid obstacle'
    asked for the turn the filter stopped, and the robot stood for 140 s until `stuck`."""
    model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(-2, -2, 2, 2))))
    angles = np.linspace(-math.pi, math.pi, 90, endpoint=False)
    model.laser_points = 0.272 * np.stack([np.cos(angles), np.sin(angles)], axis=1)
    pose = (0.0, 0.0, 0.0)
    from minitask5.explorer.behaviours import MIN_TURN_CHECK

    assert model.safety.turn_room(pose, MIN_TURN_CHECK) == (False, False)
    assert not model.safety.drive_ok(pose, -0.05, 0.0)
    v, w = model.safety.escape_command(pose)
    assert v == 0.0 and w != 0.0
    assert model.safety.safe_drive(pose, v, w, escaping=True) == (v, w)


def test_the_model_knows_when_a_turn_on_the_spot_would_hit_something():
    model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(-2, -2, 2, 2))))
    model.laser_points = np.array([[0.2, y] for y in np.linspace(-0.15, 0.05, 9)])  # a crate's face 0.2 m ahead
    assert model.safety.turn_room((0.0, 0.0, 0.0)) == (False, False)
    model.laser_points = np.array([[0.6, y] for y in np.linspace(-0.15, 0.05, 9)])
    assert model.safety.turn_room((0.0, 0.0, 0.0)) == (True, True)


def test_a_prebuilt_map_leaves_only_camera_targets():
    from minitask5.maps import rasterize_world

    world = open_world("comp4034_training")
    model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(-1, -1, 1, 1))))
    model.seed_map(rasterize_world(world, 0.05))
    assert model.coverage.seen.shape == model.grid.geometry.shape == model.keepout.mask().shape
    pose = (world.robot_pose.x, world.robot_pose.y, world.robot_pose.yaw)
    targets = model.targets(pose, blacklist=Blacklist())
    assert targets and {t.kind for t in targets} == {"unseen"}  # no laser frontier is left to explore
    # the floor is one unseen area of about 50 m^2: cut into 2 m squares, each a target of its own, so that
    # reaching the nearest (at the robot's own cell) and giving it up leaves the others
    assert len(targets) >= 10 and max(t.gain_m2 for t in targets) <= 4.0 + 1e-9
    blacklist = Blacklist(((targets[0].x, targets[0].y),))
    after = model.targets(pose, blacklist=blacklist)
    assert len(after) >= len(targets) - 1
    assert all(math.hypot(t.x - blacklist.points[0][0], t.y - blacklist.points[0][1]) > 0.4 for t in after)


def test_original_design_goal_loop_cancels_each_goal_after_the_hold_time_and_sends_again():
    arb = Arbiter(default_behaviours(BehaviourConfig(goal_hold_time=1.0), lambda text: None))
    targets = [Target(2.0, 0.0, 0.0, "frontier", 1.0), Target(0.0, 3.0, 1.57, "unseen", 2.0)]

    def ctx(now, state, driven):
        c = context(now=now, goal_state=state, targets=targets)
        c.path_length = driven
        return c

    assert arb.step(ctx(0.0, "idle", 0.0))[0].goal is not None
    assert arb.step(ctx(0.5, "active", 0.1))[0].goal is None  # held
    command, _ = arb.step(ctx(1.0, "active", 0.2))
    assert command.cancel and command.goal is None  # run for 1 s, then cancelled
    assert arb.step(ctx(1.1, "idle", 0.2))[0].goal == (2.0, 0.0, 0.0)  # and chosen again
    assert arb.step(ctx(2.1, "active", 0.22))[0].cancel  # a second in which it did not move:
    assert arb.step(ctx(2.2, "idle", 0.22))[0].goal == (0.0, 3.0, 1.57)  # that frontier is unreachable


def test_original_design_spins_a_full_circle_after_every_five_metres():
    arb = Arbiter(default_behaviours(BehaviourConfig(spin_every_distance=5.0), lambda text: None))
    ctx = context(now=0.0)
    ctx.path_length = 4.9
    assert arb.step(ctx)[1].name == "explore"
    ctx.path_length, yaw, turns = 5.0, 0.0, 0
    while True:
        ctx.pose = (0.0, 0.0, math.atan2(math.sin(yaw), math.cos(yaw)))
        command, behaviour = arb.step(ctx)
        if behaviour.name != "look around" or command.drive == (0.0, 0.0):
            break
        yaw += command.drive[1] * 0.1
        turns += 1
    assert 2 * math.pi <= turns * 0.8 * 0.1 < 2 * math.pi + 0.2  # one whole circle at 0.8 rad/s
    ctx.path_length = 9.0
    assert arb.step(ctx)[1].name == "explore"  # the next spin comes at 10 m

    ctx.path_length, ctx.pose = 10.0, (0.0, 0.0, 0.0)  # no room to turn: the safety filter holds the body still
    behaviours = []
    for i in range(200):
        ctx.now = 100.0 + 0.1 * i
        behaviours.append(arb.step(ctx)[1].name)
    assert behaviours[0] == "look around" and behaviours[-1] == "explore"
    assert behaviours.index("explore") * 0.1 <= 2.0 * 2.0 * math.pi / 0.8 + 1.5  # given up after twice its time
    ctx.path_length = 14.9
    assert arb.step(ctx)[1].name == "explore"  # and tried again 5 m further on


def test_the_start_looks_round_once_before_the_first_goal_and_gives_up_where_it_cannot_turn():
    from minitask5.explorer.behaviours import START_LOOK_ANGLE

    arb = Arbiter(default_behaviours(BehaviourConfig(start_spin_speed=1.5), lambda text: None))
    ctx, yaw, steps = context(now=0.0), 0.0, 0
    while True:
        ctx.pose, ctx.now = (0.0, 0.0, math.atan2(math.sin(yaw), math.cos(yaw))), steps * 0.1
        command, behaviour = arb.step(ctx)
        if behaviour.name != "look around":
            break
        assert command.goal is None and command.drive is not None
        yaw += command.drive[1] * 0.1
        steps += 1
    assert behaviour.name == "explore" and command.goal is not None  # the first goal comes after the look
    assert START_LOOK_ANGLE <= yaw < START_LOOK_ANGLE + 0.3  # all round but the camera's field of view
    ctx.path_length = 20.0
    assert arb.step(ctx)[1].name == "explore"  # once only

    arb = Arbiter(default_behaviours(BehaviourConfig(start_spin_speed=1.5), lambda text: None))
    ctx = context(now=0.0)  # no room to turn: the safety filter holds the body still
    behaviours = [arb.step(context(now=0.1 * i))[1].name for i in range(120)]
    assert behaviours[0] == "look around" and behaviours[-1] == "explore"
    assert behaviours.index("explore") * 0.1 <= 2.0 * START_LOOK_ANGLE / 1.5 + 1.5  # given up after twice its time


def test_the_cardinal_rule_takes_a_second_object_in_the_same_direction_for_the_first():
    from minitask5.perception.localise import Sighting
    from minitask5.perception.objects import MemoryConfig

    for rule, expected in (("cardinal", True), ("distance", False)):
        model = WorldModel(ModelConfig(known_object_rule=rule, memory=MemoryConfig(min_sightings=1)))
        camera = CameraPose(0.0, 0.0, 0.0, 0.1)
        model.memory.add(Sighting("red", 2.0, 0.2, 2.0, 0.1, "laser"), now=0.0)  # red 1 found, east
        second = Sighting("red", 4.0, -1.0, 4.1, -0.2, "laser")  # another red hydrant, also east of the robot
        assert model._is_found(second, camera) is expected


def test_no_motion_and_no_find_for_the_timeout_is_stuck():
    from minitask5.explorer.progress import ProgressWatch

    watch = ProgressWatch(timeout=10.0)
    assert not watch.stuck(0.0, 0.0, 0)
    assert not watch.stuck(9.0, 0.05, 0)  # 5 cm is not motion
    assert watch.stuck(10.0, 0.05, 0)
    assert not watch.stuck(11.0, 0.05, 1)  # a find restarts the clock
    assert not watch.stuck(20.0, 0.2, 1)  # so does driving 0.15 m
    watch.hold()  # paused
    assert not watch.stuck(100.0, 0.2, 1) and not watch.stuck(109.0, 0.2, 1) and watch.stuck(110.0, 0.2, 1)
    assert not ProgressWatch(timeout=0.0).stuck(1e6, 0.0, 0)


def test_a_goal_during_which_the_robot_does_not_move_is_given_up():
    arb = arbiter()
    first = context(now=0.0)
    assert arb.step(first)[0].goal is not None
    moving = context(now=20.0, goal_state="active")
    moving.path_length = 1.0  # it drove: the clock restarts
    assert not arb.step(moving)[0].cancel
    still = context(now=45.0, goal_state="active")
    still.path_length = 1.05
    assert not arb.step(still)[0].cancel  # 25 s without motion: not yet
    still.now = 51.0
    command, _ = arb.step(still)
    assert command.cancel and (2.0, 0.0) in arb.behaviours[-1].blacklist


def test_a_wedged_robot_backs_out_along_the_way_it_came_before_the_next_goal():
    """The real move_base in the training world: the robot wedged in the 0.5 m slot beside green box 1, DWA found
    no command, the rotate recovery saw a collision, and every later goal aborted from that spot until the
    mission ended 'stuck'."""
    arb = arbiter()
    ways_out = []
    targets = [Target(2.0, 0.0, 0.0, "frontier", 1.0), Target(-2.0, 0.0, 0.0, "frontier", 2.0)]

    def at(now, state, driven):
        ctx = context(now=now, goal_state=state, targets=targets)
        ctx.path_length = driven
        ctx.escape = lambda: ways_out.append(now) or (-0.05, 0.1)
        return ctx

    assert arb.step(at(0.0, "idle", 0.0))[0].goal[:2] == (2.0, 0.0)
    assert arb.step(at(10.0, "active", 1.0))[0].goal is None  # drove 1 m, then stopped in the slot
    command, _ = arb.step(at(41.0, "active", 1.02))  # 31 s without driving 0.1 m: the goal stalled
    assert command.cancel and not ways_out
    command, _ = arb.step(at(41.1, "aborted", 1.02))
    assert command.drive == (-0.05, 0.1) and command.escaping and command.goal is None
    command, _ = arb.step(at(45.0, "idle", 1.2))
    assert command.drive == (-0.05, 0.1)  # 0.18 m out of 0.4 m
    command, _ = arb.step(at(50.0, "idle", 1.45))  # backed out: the next goal
    assert command.drive is None and command.goal[:2] == (-2.0, 0.0)


def test_a_goal_that_fails_after_a_long_pause_is_no_wedge():
    """The wedge clock counted a pause (or a stale scan, a blind camera) as time without driving: a goal failing
    soon after the robot was held still for 20 s started a back-out from open floor."""
    arb = arbiter()
    ways_out = []

    def at(now, state, driven):
        ctx = context(now=now, goal_state=state)
        ctx.path_length = driven
        ctx.escape = lambda: ways_out.append(now) or (-0.05, 0.1)
        return ctx

    arb.step(at(0.0, "idle", 0.0))
    arb.step(at(1.0, "active", 0.5))
    arb.hold()  # paused from 1 s to 40 s: the mission asks no behaviour
    arb.step(at(40.0, "idle", 0.5))  # resumed: the goal is sent again
    command, _ = arb.step(at(42.0, "aborted", 0.52))
    assert not ways_out and command.drive is None  # no back-out: chosen again or the next target


def test_a_goal_that_fails_while_the_robot_drives_needs_no_way_out():
    arb = arbiter()
    arb.step(context(now=0.0))
    moving = context(now=5.0, goal_state="aborted")
    moving.path_length = 0.8
    moving.escape = lambda: (-0.05, 0.0)
    command, _ = arb.step(moving)
    assert command.drive is None and command.goal is not None


def test_the_report_keeps_the_path_and_the_grid_beside_it(tmp_path):
    import json

    from minitask5.explorer.report import write_report
    from minitask5.maps import load_map

    model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(-2, -2, 2, 2))))
    for i in range(101):
        model.add_pose((0.01 * i * 3, 0.0, 0.0))  # 3 m in 3 cm steps
    ranges = np.full(360, 1.5)
    for _ in range(3):  # three scans make the floor certain
        model.add_scan((0.0, 0.0, 0.0), classify_scan(ranges, 0.0, math.radians(1), 0.1, 3.5))
    write_report(model, tmp_path / "report.json", "explored", 12.0)
    report = json.loads((tmp_path / "report.json").read_text())
    assert report["path"][0] == [0, 0] and report["path"][-1] == [3.0, 0]
    assert 25 <= len(report["path"]) <= 32  # thinned to 0.1 m
    saved = load_map(tmp_path / "report_map.yaml")
    assert (saved.data == 100).sum() > 100 and (saved.data == 0).sum() > 1000  # the ring wall and the floor
    assert (tmp_path / "report.png").exists()


def test_the_report_picture_has_a_title_a_scale_bar_a_legend_and_the_unreached_regions(tmp_path):
    import json

    import cv2

    from minitask5.explorer.giveup import Unreached
    from minitask5.explorer.report import map_image, write_report

    model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(-2, -2, 2, 2))))
    model.add_pose((0.0, 0.0, 0.0))
    for _ in range(3):
        model.add_scan((0.0, 0.0, 0.0), classify_scan(np.full(360, 1.5), 0.0, math.radians(1), 0.1, 3.5))
    away = Unreached(1.0, -1.0, 2.0, "frontier", "move_base aborted it")
    data = write_report(model, tmp_path / "report.json", "unreachable", 42.0, unreached=[away])
    assert json.loads((tmp_path / "report.json").read_text())["unreached"] == [
        {"x": 1.0, "y": -1.0, "area_m2": 2.0, "kind": "frontier", "why": "move_base aborted it"}]
    picture = cv2.imread(str(tmp_path / "report.png"))
    plain = map_image(model)
    assert picture.shape[1] == plain.shape[1] and picture.shape[0] >= plain.shape[0]
    assert data["finished"] == "unreachable"
    map_only = (model.grid.geometry.height * 4, model.grid.geometry.width * 4)  # all of it observed: no crop
    assert plain.shape[0] > map_only[0] + 26  # the title band and the legend
    ringed = picture[26:26 + map_only[0]]
    assert np.any(np.all(ringed == (0, 140, 255), axis=2))  # the unreached region's ring, in orange
    corner = ringed[-40:, :120]
    assert np.count_nonzero(np.all(corner == (0, 0, 0), axis=2)) > 40  # the black 1 m bar and its label
    assert np.any(np.all(ringed == (140, 230, 250), axis=2))  # the floor no camera image has seen, in yellow


def test_the_report_picture_is_cropped_to_what_was_observed():
    from minitask5.explorer.report import map_image

    model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(-10, -10, 10, 10))))
    for _ in range(3):
        model.add_scan((0.0, 0.0, 0.0), classify_scan(np.full(360, 1.5), 0.0, math.radians(1), 0.1, 3.5))
    picture = map_image(model)
    side = 4 * (3.0 + 1.0) / model.grid.geometry.resolution  # the 3 m ring and half a metre round it, 4 px a cell
    assert picture.shape[1] <= side + 8 and picture.shape[0] <= side + 26 + 3 * 22 + 8


def square_room_model(**config):
    """A model of a closed 3 m x 3 m room (inner faces at +-1.5 m) mapped from its centre, the camera having
    seen it all."""
    from minitask5.sim.laser import Laser, LaserConfig
    from minitask5.sim.scene import build_scene
    from minitask5.world import parse_world

    room = parse_world({"name": "square", "robot": {"pose": [0, 0, 0]}, "walls": [
        {"center": [0, 1.55], "size": [3.2, 0.1]}, {"center": [0, -1.55], "size": [3.2, 0.1]},
        {"center": [1.55, 0], "size": [3.2, 0.1], "yaw": math.pi / 2},
        {"center": [-1.55, 0], "size": [3.2, 0.1], "yaw": math.pi / 2}]})
    laser = Laser(build_scene(room), LaserConfig(beams=360))
    model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(-2, -2, 2, 2)), **config))
    for _ in range(3):
        cfg = laser.config
        model.add_scan((0.0, 0.0, 0.0), classify_scan(laser.scan(0.0, 0.0, 0.0, np.random.default_rng(0)),
                                                      cfg.angle_min, cfg.angle_increment, cfg.range_min,
                                                      cfg.range_max))
    model.coverage.seen[:] = model.coverage.checked[:] = True
    g = model.grid.geometry
    rows, cols = np.indices(g.shape)
    return model, g.origin_x + (cols + 0.5) * g.resolution, g.origin_y + (rows + 0.5) * g.resolution


def unsee(model, where) -> None:
    """The camera has neither seen the cells ``where`` nor checked them for tiles."""
    model.coverage.seen[where] = model.coverage.checked[where] = False


def test_goals_keep_room_to_turn_where_the_area_allows():
    model, xs, ys = square_room_model(min_unseen_area=0.05)
    # the camera has seen all but a strip along the north wall (next to the robot, but hugging the wall)
    # that opens into a block in the north-east corner (far, but roomy)
    unsee(model, (ys > 1.2) | ((xs > 0.6) & (ys > 0.5)))
    unseen = [t for t in model.targets((-1.0, 0.8, 0.0), blacklist=Blacklist()) if t.kind == "unseen"]
    assert unseen
    goal = unseen[0]
    assert 1.5 - abs(goal.x) >= 0.28 and 1.5 - abs(goal.y) >= 0.28, (goal.x, goal.y)  # room to turn there


def test_an_unseen_area_is_looked_at_from_seen_floor_not_driven_into():
    """generated_4 seed 3: sent to the edge of floor the camera had not seen, the robot turned there and its rear
    swept onto a tile nobody had seen. The goal is a cell where the body turns over seen floor only, facing the
    area, with the area in view."""
    from minitask5.navigation.escape import TURN_RADIUS

    model, xs, ys = square_room_model(min_unseen_area=0.05)
    unsee(model, (xs > 0.3) & (ys < -0.3))  # the south-east corner: 1.2 m x 1.2 m not seen
    model.near_floor = 0.26
    unseen = [t for t in model.targets((-1.0, 0.8, 0.0), blacklist=Blacklist()) if t.kind == "unseen"]
    assert len(unseen) == 1
    goal = unseen[0]
    outside = (xs <= 0.3) | (ys >= -0.3)
    near_goal = np.hypot(xs - goal.x, ys - goal.y) <= TURN_RADIUS
    assert outside[near_goal].all(), (goal.x, goal.y)  # the body turning there covers seen floor only
    bearing = math.atan2(-0.9 - goal.y, 0.9 - goal.x)
    assert abs(math.remainder(goal.yaw - bearing, 2 * math.pi)) < 0.5  # facing the corner
    assert goal.gain_m2 == pytest.approx((1.2 - 0.18) ** 2, rel=0.15)  # m^2: drivable, 0.18 m off the walls


def test_floor_left_unseen_counts_only_what_a_path_reaches():
    """scenario_slit: the room behind the slit (mapped through it, never entered) made a mission that had seen
    all its own room look 1.9 m^2 short."""
    from minitask5.sim.laser import Laser, LaserConfig
    from minitask5.sim.scene import build_scene
    from minitask5.world import parse_world

    walls = [{"center": [1.0, 1.05], "size": [4.2, 0.1]}, {"center": [1.0, -1.05], "size": [4.2, 0.1]},
             {"center": [-1.05, 0], "size": [2.2, 0.1], "yaw": math.pi / 2},
             {"center": [3.05, 0], "size": [2.2, 0.1], "yaw": math.pi / 2},
             {"center": [1.0, 0.55], "size": [0.9, 0.1], "yaw": math.pi / 2},  # the slit: 0.2 m at y = 0
             {"center": [1.0, -0.55], "size": [0.9, 0.1], "yaw": math.pi / 2}]
    rooms = parse_world({"name": "two", "robot": {"pose": [0, 0, 0]}, "walls": walls})
    laser = Laser(build_scene(rooms), LaserConfig(beams=720))
    model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(-1.5, -1.5, 3.5, 1.5))))
    cfg = laser.config
    for x in (0.0, 2.0):  # both rooms mapped, as if seen through the slit
        scan = laser.scan(x, 0.0, 0.0, np.random.default_rng(0))
        for _ in range(3):
            model.add_scan((x, 0.0, 0.0), classify_scan(scan, cfg.angle_min, cfg.angle_increment, cfg.range_min,
                                                        cfg.range_max))
    model.add_pose((0.0, 0.0, 0.0))
    own_room = (1.95 - 2 * 0.18) * (2.0 - 2 * 0.18)  # m^2: at most the drivable floor of the robot's room
    assert 0.7 * own_room < model.camera_unseen_m2() < 1.05 * own_room  # the other room (as large) not counted


@pytest.mark.parametrize("join, expected", [(0.0, 0), (1.0, 1)])
def test_unseen_pieces_too_small_alone_but_near_each_other_are_one_target(join, expected):
    model, xs, ys = square_room_model(unseen_join=join, sweep_min_area=0.0)  # min_unseen_area 0.3 m^2
    for x0 in (-0.9, 0.0):  # two 0.4 m x 0.4 m pieces (0.16 m^2 each), 0.5 m apart
        unsee(model, (xs > x0) & (xs < x0 + 0.4) & (ys > -0.2) & (ys < 0.2))
    unseen = [t for t in model.targets((-1.0, 0.8, 0.0), blacklist=Blacklist()) if t.kind == "unseen"]
    assert len(unseen) == expected
    if unseen:
        assert unseen[0].gain_m2 == pytest.approx(0.32, abs=0.03)  # m^2: both pieces, not the gap between


def test_slivers_too_small_for_a_target_are_looked_at_once_nothing_larger_is_left():
    """Training seed 1 ended 'explored' with 1.11 m^2 the camera had not seen, in slivers each under
    min_unseen_area (behind boxes, at wall feet): the explorer's own report called the search unfinished."""
    model, xs, ys = square_room_model(unseen_join=0.0)  # min_unseen_area 0.3 m^2, sweep_min_area 0.1 m^2
    sliver = (xs > 0.8) & (xs < 1.2) & (ys > -0.2) & (ys < 0.2)  # 0.16 m^2 by the east wall
    unsee(model, sliver)
    model.near_floor = 0.26
    assert not model.targets((-1.0, 0.8, 0.0), blacklist=Blacklist())  # under sweep_until (0.8 m^2) left: done
    model, xs, ys = square_room_model(unseen_join=0.0, sweep_until=0.1)
    unsee(model, sliver)
    model.near_floor = 0.26
    unseen = model.targets((-1.0, 0.8, 0.0), blacklist=Blacklist())
    assert [t.kind for t in unseen] == ["sliver"] and unseen[0].one_try
    assert len(unseen) == 1
    goal = unseen[0]
    assert not sliver[model.grid.geometry.cell_of(goal.x, goal.y)]  # a view of it, not a drive into it
    assert abs(math.remainder(goal.yaw - math.atan2(0.0 - goal.y, 1.0 - goal.x), 2 * math.pi)) < 0.5
    unsee(model, (xs < -0.3) & (ys < -0.3))  # a larger area left: the sliver waits
    assert {t.kind for t in model.targets((-1.0, 0.8, 0.0), blacklist=Blacklist())} == {"unseen"}
    assert all(t.gain_m2 > 0.3 for t in model.targets((-1.0, 0.8, 0.0), blacklist=Blacklist()))


def test_slivers_beyond_sweep_reach_wait_for_the_near_ones_and_then_the_nearest_is_looked_at():
    """The prebuilt-map mission (clean-clone make test) ran into its 600 s limit driving 9 m for a 0.1 m^2
    sliver, one after another: far slivers wait while a near one is left. But hard_19 ended 'explored' with
    1.03 m^2 unseen in slivers all beyond sweep_reach: with none near, the nearest is looked at (once)."""
    looked_at = {}
    for reach in (3.0, 0.3, 0.05):
        model, xs, ys = square_room_model(unseen_join=0.0, sweep_until=0.1, sweep_reach=reach)
        unsee(model, (xs > 0.8) & (xs < 1.2) & (ys > -0.2) & (ys < 0.2))  # by the east wall
        unsee(model, (xs > -1.2) & (xs < -0.8) & (ys > -1.2) & (ys < -0.8))  # the SW corner
        model.near_floor = 0.26
        targets = model.targets((-1.0, 0.8, 0.0), blacklist=Blacklist())
        assert {t.kind for t in targets} == {"sliver"} and all(t.one_try for t in targets)
        looked_at[reach] = [t.look_at for t in targets]
    corner, east = (-1.0, -1.0), (1.0, 0.0)
    assert sorted(looked_at[3.0]) == [corner, east]
    assert looked_at[0.3] == [corner]  # the corner's view is 0.1 m off: the far one waits
    # none within reach: all, nearest first, so that the one under way stays offered (offered alone, the nearest
    # was dropped as soon as another came out nearer: test_mission ping-ponged between two to the time limit)
    assert looked_at[0.05] == [corner, east]


def test_a_sliver_whose_goal_fails_is_given_up_at_once():
    """The training world on the real move_base: views of slivers aborted beside the slanted posts came back
    after the back-off, one after another, until the mission ran into its time limit."""
    arb = arbiter()
    sliver = Target(1.0, 1.0, 0.0, "sliver", 1.0, gain_m2=0.15, one_try=True)
    arb.step(context(now=0.0, targets=[sliver]))
    arb.step(context(now=2.0, goal_state="aborted", targets=[sliver]))
    explore = arb.behaviours[-1]
    assert [(f.x, f.y, f.retry_at) for f in explore.given_up.failed] == [(1.0, 1.0, math.inf)]
    assert not explore.given_up.retry_now(3.0)  # nothing waits: the mission can end


def test_a_sliver_view_missed_for_a_check_is_kept_while_its_area_is_still_unseen():
    """test_mission: the end sweep's view of a near sliver went missing for a cycle, only a far one was offered,
    the robot turned for it, then back, to and fro until the 600 s limit."""
    near = Target(1.0, 0.0, 0.0, "sliver", 1.0, path_m=1.0, gain_m2=0.2, look_at=(1.5, 0.5), one_try=True)
    far = Target(-6.0, 0.0, 3.14, "sliver", 6.0, path_m=6.0, gain_m2=0.2, look_at=(-6.5, 0.5), one_try=True)
    unseen = {"m2": 0.2}

    def ctx(now, offered):
        c = context(now=now, goal_state="idle" if now == 0.0 else "active", targets=offered)
        c.path_length = now  # driving all along
        c.unseen_m2 = lambda x, y, radius: unseen["m2"] if math.hypot(x - 1.5, y - 0.5) < radius else 0.2
        return c

    arb = arbiter()
    assert arb.step(ctx(0.0, [near, far]))[0].goal[:2] == (1.0, 0.0)
    sent = [arb.step(ctx(2.1 * i, [far]))[0].goal for i in (1, 2)]  # its view missed for two checks
    assert sent == [None, None]  # kept: its area is still unseen
    assert arb.step(ctx(6.3, [far]))[0].goal[:2] == (-6.0, 0.0)  # a third: given up for the other
    arb = arbiter()
    arb.step(ctx(0.0, [near, far]))
    unseen["m2"] = 0.05  # seen, all but a corner: gone for good
    assert arb.step(ctx(2.1, [far]))[0].goal[:2] == (-6.0, 0.0)


def test_a_given_up_target_is_never_sent_again_even_if_the_search_offers_it():
    arb = arbiter()
    stubborn = [Target(2.0, 0.0, 0.0, "frontier", 1.0), Target(0.0, 3.0, 1.57, "unseen", 2.0)]

    def ctx(now, state):
        c = context(now=now, goal_state=state)
        c.targets = lambda blacklist: list(stubborn)  # a search that ignores the blacklist
        c.path_length = now  # driving all along: only the goal timeout ends the goal
        return c

    assert arb.step(ctx(0.0, "idle"))[0].goal[:2] == (2.0, 0.0)
    assert arb.step(ctx(91.0, "active"))[0].cancel
    sent = [arb.step(ctx(91.0 + 0.1 * i, "idle" if i == 0 else "active"))[0].goal for i in range(20)]
    assert [g[:2] for g in sent if g is not None] == [(0.0, 3.0)]  # the other one, once


def test_without_the_reachability_rule_a_frontier_behind_a_closed_gap_is_still_a_target():
    from minitask5.sim.laser import Laser, LaserConfig
    from minitask5.sim.scene import build_scene
    from minitask5.world import parse_world

    # a room whose east wall has a 0.3 m slit: too narrow for the robot, but the laser sees through it
    walls = [{"center": [0, 1.55], "size": [3.2, 0.1]}, {"center": [0, -1.55], "size": [3.2, 0.1]},
             {"center": [-1.55, 0], "size": [3.2, 0.1], "yaw": math.pi / 2},
             {"center": [1.55, 0.875], "size": [1.45, 0.1], "yaw": math.pi / 2},
             {"center": [1.55, -0.875], "size": [1.45, 0.1], "yaw": math.pi / 2}]
    room = parse_world({"name": "slit", "robot": {"pose": [0, 0, 0]}, "walls": walls})
    laser = Laser(build_scene(room), LaserConfig(beams=360))
    for rule, expect_beyond in ((True, False), (False, True)):
        model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(-2, -2, 4, 2)), reachable_targets_only=rule))
        cfg = laser.config
        for _ in range(3):
            model.add_scan((0.0, 0.0, 0.0), classify_scan(laser.scan(0.0, 0.0, 0.0, np.random.default_rng(0)),
                                                          cfg.angle_min, cfg.angle_increment, cfg.range_min,
                                                          cfg.range_max))
        frontiers = [t for t in model.targets((0.0, 0.0, 0.0), blacklist=Blacklist()) if t.kind == "frontier"]
        assert any(t.x > 1.6 for t in frontiers) is expect_beyond, (rule, [(t.x, t.y) for t in frontiers])
    closed = model.closed_regions((0.0, 0.0, 0.0))  # what the body cannot get to, to be named at the end
    assert closed and all(t.x > 1.5 and t.kind == "closed" for t in closed) and max(t.gain_m2 for t in closed) >= 1.0


def slit_room_model(config: ModelConfig = ModelConfig()):
    """A model of scenario_slit scanned three times from (0.6, 1.0), facing east: its own room mapped, and the
    room behind the slit (x 3.05, y 1.375-1.625, 2.4 m east) glimpsed through it. Returns (model, pose)."""
    from pathlib import Path

    from minitask5.sim.laser import Laser, LaserConfig
    from minitask5.sim.scene import build_scene
    from minitask5.world import open_world

    world = open_world(str(Path(__file__).resolve().parents[1] / "data" / "worlds" / "scenario_slit.yaml"))
    laser, rng = Laser(build_scene(world), LaserConfig()), np.random.default_rng(1)
    model = WorldModel(config)
    cfg = laser.config
    pose = (0.6, 1.0, 0.0)
    model.add_pose(pose)
    for _ in range(3):
        model.add_scan(pose, classify_scan(laser.scan(*pose, rng), cfg.angle_min, cfg.angle_increment, cfg.range_min,
                                           cfg.range_max))
    return model, pose


def test_a_room_glimpsed_through_a_slit_from_afar_is_named_closed():
    """scenario_slit: the robot saw all of its own room from near its start and ended `explored`: the frontier
    through the slit had cells at the slit's mouth within reach, so the room beyond was not named."""
    model, pose = slit_room_model()
    closed = model.closed_regions(pose)
    assert closed and all(t.x > 3.1 for t in closed), [(t.x, t.y) for t in closed]


def test_before_a_room_behind_a_slit_is_named_the_robot_looks_at_it_once_from_as_near_as_it_can_get():
    """scenario_pocket through ROS (ci23): the robot looked into the L from its corner, the L's north wall seen
    only at grazing angles stayed half mapped, and the mission ended `unreachable` naming the sliver beside
    it as a room. Now the search's last target is one look from the reachable cell nearest each such region."""
    model, pose = slit_room_model(ModelConfig(min_unseen_area=1e9, sweep_min_area=0.0))  # laser targets only
    visited, looks = Blacklist(tolerance=0.4), []
    for _ in range(12):  # visit every target offered, as Explore does, until none is left
        offered = model.targets(pose, visited)
        looks += [t for t in offered if t.kind == "look"]
        visited = visited.plus(*[(t.x, t.y) for t in offered])
    assert len(looks) == 1, [(t.x, t.y) for t in looks]  # one look, not one from each cell further off
    look = looks[0]
    assert look.one_try and abs(look.yaw) < 0.5 and math.hypot(look.x - 3.05, look.y - 1.5) < 0.5, look
    assert model.closed_regions(pose)  # still named at the end if the look shows no way in


def test_floor_beyond_a_solid_wall_is_no_closed_room():
    """tb3_real table at 725e17e: 11 of 33 missions ended `unreachable` naming "rooms" outside the arena: floor
    cleared behind walls by beams with no return (the LDS-01's zeros off dark or shiny walls) before the wall
    was mapped. The room behind the slit is joined to the robot's floor through the slit; wall the slit up,
    and what lies behind is no room."""
    model, pose = slit_room_model()
    assert model.closed_regions(pose)  # seen through the slit (x 3.05, y 1.375-1.625)
    g = model.grid.geometry
    xs, ys = g.centers_of(*np.indices(g.shape).reshape(2, -1)).T
    slit = ((np.abs(xs - 3.05) <= 0.06) & (np.abs(ys - 1.5) <= 0.2)).reshape(g.shape)
    model.grid.log_odds[slit], model.grid.observed[slit] = 5.0, True  # the slit mapped as wall
    assert model.closed_regions(pose) == []


def test_every_goal_is_a_cell_the_robot_can_stand_on_even_where_a_wall_is_half_mapped():
    """scenario_pocket: a frontier in a wall the laser had not mapped whole, all of whose drivable cells were
    near visited goals, was sent as the wall cell itself; the navigator refused it three times ('the goal lies
    in an obstacle') and the mission ended naming it."""
    model, xs, ys = square_room_model()
    hole = (np.abs(xs - 1.55) < 0.1) & (np.abs(ys) < 0.3)  # the east wall, unknown over 0.6 m
    model.grid.log_odds[hole], model.grid.observed[hole] = 0.0, False
    pose = (0.0, 0.0, 0.0)
    near_hole = [t for t in model.targets(pose, blacklist=Blacklist()) if t.kind == "frontier" and t.x > 0.8]
    assert near_hole  # the hole is a frontier, its goal off the wall
    visited = [(1.0, y) for y in (-0.35, 0.0, 0.35)]  # been there, looked at it: 0.47 m from the wall
    costs, drivable, _ = model._path_costs(pose)
    g = model.grid.geometry
    for target in model.targets(pose, blacklist=Blacklist(tuple(visited))):
        assert np.isfinite(costs[g.cell_of(target.x, target.y)]), target  # never a cell in the wall


def test_the_sliver_behind_a_box_at_a_corridors_end_is_no_closed_room():
    """scenario_pocket: unknown floor behind the box at the end of the L, with a few unreachable free cells
    beside it, was named 'no way in wide enough for the body' and the mission ended `unreachable`."""
    from pathlib import Path

    from minitask5.sim.laser import Laser, LaserConfig
    from minitask5.sim.scene import build_scene
    from minitask5.world import open_world

    world = open_world(str(Path(__file__).resolve().parents[1] / "data" / "worlds" / "scenario_pocket.yaml"))
    laser, rng = Laser(build_scene(world), LaserConfig()), np.random.default_rng(1)
    model = WorldModel(ModelConfig())
    cfg = laser.config
    for pose in [(2.0, 1.5, math.pi), (1.0, 0.5, -1.5), (1.1, -1.0, -1.5), (1.0, -2.5, 0.0), (1.5, -2.5, 0.0)]:
        model.add_pose(pose)
        for _ in range(3):
            model.add_scan(pose, classify_scan(laser.scan(*pose, rng), cfg.angle_min, cfg.angle_increment,
                                               cfg.range_min, cfg.range_max))
        assert model.closed_regions(pose) == [], pose


def test_a_mission_with_nothing_left_but_a_room_behind_a_slit_ends_unreachable_naming_it():
    from minitask5.explorer.behaviours import NO_WAY_IN

    messages = []
    explore = Explore(BehaviourConfig(), messages.append)
    beyond = Target(2.3, 0.0, 0.0, "closed", 0.0, math.inf, 4.2)
    patience = BehaviourConfig().done_patience
    for now in (5.0, 5.0 + patience):
        c = context(now=now, targets=[])
        c.closed_regions = lambda: [beyond]
        command = explore.act(c)
    assert command.done == "unreachable"
    assert [(u.x, u.y, u.area_m2, u.why) for u in explore.unreached] == [(2.3, 0.0, 4.2, NO_WAY_IN)]
    assert explore.act(context(now=5.0 + patience, targets=[])).done == "explored"  # nothing closed: explored


@pytest.mark.parametrize("between", ["takeover", "hold", "targets"])
def test_the_end_waits_for_done_patience_of_acts_in_a_row_that_found_nothing(between):
    """Two cycles with no target, seconds apart, are no end when something came between: a higher behaviour
    (the robot turned off a tile into the planner's margin, where no path leaves for a moment), a hold, or a
    cycle that found a target."""
    arb = arbiter()
    patience = BehaviourConfig().done_patience
    assert arb.step(context(now=0.0, targets=[]))[0].done is None
    if between == "takeover":
        assert arb.step(context(now=0.5, front=0.2, targets=[]))[1].name == "avoid obstacle"
    elif between == "hold":
        held = context(now=0.5, targets=[])
        held.hold = "the latest scan is stale"
        arb.step(held)
    else:
        assert arb.step(context(now=0.5))[0].goal is not None
    assert arb.step(context(now=patience + 1.0, targets=[]))[0].done is None  # its patience starts again
    assert arb.step(context(now=2 * patience + 1.0, targets=[]))[0].done == "explored"


def test_a_goal_dropped_from_outside_is_sent_again_on_its_old_clock():
    arb = arbiter()
    assert arb.step(context(now=0.0))[0].goal == (2.0, 0.0, 0.0)
    assert arb.step(context(now=1.0, goal_state="active"))[0].goal is None
    command, _ = arb.step(context(now=5.0, goal_state="idle"))  # e.g. the node cancelled it while paused
    assert command.goal == (2.0, 0.0, 0.0)
    assert arb.behaviours[-1].sent_at == 0.0  # the same target keeps its goal_timeout clock


def test_a_frontier_survives_behind_the_band_a_moving_laser_crossed_only_once():
    from minitask5.sim.laser import Laser, LaserConfig
    from minitask5.sim.scene import build_scene
    from minitask5.world import parse_world

    # open floor: walls 8 m away, beyond the laser's 3.5 m, so every beam clears to its range
    walls = [{"center": [0, 8], "size": [16, 0.1]}, {"center": [0, -8], "size": [16, 0.1]},
             {"center": [-8, 0], "size": [16, 0.1], "yaw": math.pi / 2},
             {"center": [8, 0], "size": [16, 0.1], "yaw": math.pi / 2}]
    floor = parse_world({"name": "open", "robot": {"pose": [0, 0, 0]}, "walls": walls})
    laser = Laser(build_scene(floor), LaserConfig(beams=360))
    cfg = laser.config
    model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(-5, -5, 6, 5))))

    def scan_from(x):
        ranges = laser.scan(x, 0.0, 0.0, np.random.default_rng(0))
        model.add_scan((x, 0.0, 0.0), classify_scan(ranges, cfg.angle_min, cfg.angle_increment, cfg.range_min,
                                                    cfg.range_max))

    for _ in range(3):
        scan_from(0.0)
    scan_from(1.0)  # one scan 1 m on: the floor 3.5..4.5 m east is observed once, undecided
    from minitask5.mapping.frontiers import frontier_cells

    grid = model.grid
    cells = frontier_cells(grid.frontier_free(), grid.unknown(), grid.geometry, model.config.frontiers.min_pocket)
    rows, cols = np.nonzero(cells)
    points = grid.geometry.centers_of(rows, cols)
    assert np.any((points[:, 0] > 4.0) & (np.abs(points[:, 1]) < 1.0))  # the frontier stands behind the band
    assert any(t.kind == "frontier" for t in model.targets((1.0, 0.0, 0.0), blacklist=Blacklist()))


def test_later_sightings_of_a_found_object_keep_refining_it_unless_the_cardinal_rule_skips_them():
    world = open_world("comp4034_training")
    for rule, expect_more in (("distance", True), ("cardinal", False)):
        sim = Simulator(world, SimConfig(seed=2))
        model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(-3, -5, 7, 5)), known_object_rule=rule))
        cfg = sim.config.laser
        intrinsics = Intrinsics.from_fov(640, 480, WAFFLE.camera_hfov)
        for step, y in enumerate((1.4, 1.35, 1.3, 1.2, 1.1, 1.0, 0.9)):  # found 1.6 m away, then driving nearer
            sim.body.x, sim.body.y, sim.body.yaw = 1.0, y, -1.57
            scan = classify_scan(sim.scan(), cfg.angle_min, cfg.angle_increment, cfg.range_min, cfg.range_max)
            model.add_scan(sim.sensor_pose(WAFFLE.scan_xyz), scan)
            cx, cy, cyaw = sim.sensor_pose(WAFFLE.camera_xyz)
            model.add_image(sim.image(), intrinsics, CameraPose(cx, cy, cyaw, WAFFLE.camera_height), now=step * 0.1)
        (hydrant,) = model.found_objects()
        assert (hydrant.sightings > 3) is expect_more, (rule, hydrant.sightings)
        assert math.hypot(hydrant.x - 1.026, hydrant.y + 0.236) < 0.2


def test_the_grid_takes_a_scan_at_most_once_per_map_update_period_while_the_laser_points_follow_every_scan():
    model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(-2, -2, 2, 2)), map_update_period=1.0))
    near, far = np.full(360, 1.0), np.full(360, 1.5)
    for stamp, ranges, grid_updated in ((10.0, near, True), (10.5, far, False), (11.0, far, True),
                                        (5.0, near, True)):  # time ran back (a bag looped): take it
        before = model.grid.version
        assert model.grid_due(stamp) == grid_updated
        model.add_scan((0.0, 0.0, 0.0), classify_scan(ranges, 0.0, math.radians(1), 0.1, 3.5), stamp)
        assert (model.grid.version > before) == grid_updated
        assert np.hypot(*model.laser_points[0]) == ranges[0]


def test_a_frontier_that_survives_a_visit_is_offered_again_with_a_goal_away_from_the_visit():
    from minitask5.maps import GridMap

    data = np.full((60, 60), -1, dtype=np.int8)  # 3 m x 3 m at 0.05 m, origin (0, 0)
    data[:, :30] = 0  # the west half known free, the east half unknown: a frontier along x = 1.5 m
    data[0, :], data[-1, :], data[:, 0] = 100, 100, 100
    model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(0, 0, 3, 3))))
    model.seed_map(GridMap(data, 0.05, (0.0, 0.0)))
    pose = (0.5, 1.5, 0.0)
    first = [t for t in model.targets(pose, Blacklist()) if t.kind == "frontier"][0]
    again = [t for t in model.targets(pose, Blacklist(((first.x, first.y),))) if t.kind == "frontier"]
    assert again, "the frontier is still there: it must be offered again"
    assert math.hypot(again[0].x - first.x, again[0].y - first.y) > 0.4


def test_a_failed_goal_comes_back_at_once_when_the_map_round_it_changes():
    from minitask5.explorer.giveup import GivenUp, RetryConfig

    given_up = GivenUp(RetryConfig(retries=2, retry_after=60.0, map_change=40))
    given_up.fail(1.0, 1.0, "aborted", now=0.0, signature=(100, 10, 0))
    assert not given_up.revive_changed(5.0, lambda x, y: (120, 10, 0))  # 20 cells more: not enough
    assert (1.0, 1.0) in given_up.kept_out(5.0)
    revived = given_up.revive_changed(6.0, lambda x, y: (100, 10, 45))  # a tile seen there since
    assert [(e.x, e.y) for e in revived] == [(1.0, 1.0)] and (1.0, 1.0) not in given_up.kept_out(6.0)
    for now in (7.0, 8.0, 9.0, 10.0, 11.0):  # failing again and again, the map changing each time
        given_up.fail(1.0, 1.0, "aborted", now=now, signature=(100 + 50 * int(now), 10, 0))
        given_up.revive_changed(now + 0.5, lambda x, y: (10000, 10, 0))
    assert given_up.failed[0].failures == 6 and (1.0, 1.0) in given_up.kept_out(1e6)  # bounded: 2 x (2 + 1)


def test_a_map_changing_round_a_robot_that_has_not_left_the_place_brings_no_failed_goal_back():
    """In-process training seed 1: wedged beside a box, turning on the spot, the robot kept changing the map round
    the goal it had given up, which brought it back at once, five times, until the mission ended `stuck`."""
    from minitask5.explorer.giveup import GivenUp, RetryConfig

    given_up = GivenUp(RetryConfig(retries=2, retry_after=60.0, map_change=40, news_distance=1.0))
    given_up.fail(1.4, -3.6, "interrupted", now=0.0, signature=(100, 10, 0), robot=(1.72, -2.97))
    changed = lambda x, y: (200, 10, 0)  # noqa: E731
    assert not given_up.revive_changed(5.0, changed, robot=(1.75, -2.95))  # still there: no news
    assert given_up.revive_changed(6.0, changed, robot=(0.5, -2.0))  # seen again after leaving: news


def test_the_map_signature_counts_what_the_map_holds_round_a_place():
    model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(-2, -2, 2, 2))))
    before = model.map_signature(1.0, 0.0)
    for _ in range(3):
        model.add_scan((0.0, 0.0, 0.0), classify_scan(np.full(360, 1.5), 0.0, math.radians(1), 0.1, 3.5))
    after = model.map_signature(1.0, 0.0)
    assert after[0] > before[0] + 100 and after[1] > before[1]  # the floor and the ring wall seen


def test_nothing_left_on_a_map_no_scan_has_reached_is_no_end_of_the_mission():
    """Under load the first scans came before their transforms: the grid stayed empty (no frontier, no target)
    and the mission ended `explored` after 3.5 s with 0 m driven. An empty grid is not an explored one."""
    explore = Explore(BehaviourConfig(), lambda text: None)
    patience = BehaviourConfig().done_patience
    for now in (0.0, 1.0, patience + 1.0, 4.0 * patience):
        c = context(now=now, targets=[])
        c.map_updated_at = -math.inf  # no scan placed yet
        assert explore.act(c).done is None, now
    c = context(now=4.0 * patience + 0.1, targets=[])
    assert explore.act(c).done is None  # the first scan placed shows nothing: patience runs from then
    assert explore.act(context(now=5.0 * patience + 0.2, targets=[])).done == "explored"


def _corridor_to_a_side_frontier(width: float, goal_xy_tolerance: float = 0.25) -> WorldModel:
    """A 3 m x 3 m map: a corridor of ``width`` m running north along x = 1.5 m, walls elsewhere, and
    unknown floor east of its top end (a frontier beside the corridor, not ahead of it)."""
    from minitask5.maps import GridMap

    data = np.full((60, 60), 100, dtype=np.int8)
    west, east = int(round((1.5 - width / 2) / 0.05)), int(round((1.5 + width / 2) / 0.05))
    data[4:52, west:east] = 0
    data[40:52, east:58] = -1
    model = WorldModel(ModelConfig(grid=GridConfig(initial_extent=(0, 0, 3, 3)), goal_xy_tolerance=goal_xy_tolerance))
    model.seed_map(GridMap(data, 0.05, (0.0, 0.0)))
    return model


def test_a_frontier_goal_where_the_body_cannot_turn_keeps_the_heading_it_arrives_with():
    """In-process training seed 3: a frontier goal in a strip too narrow to turn in faced the frontier, 1.4 rad
    off the way in; the navigator stopped within its tolerance, could not turn either way, backed off, rotated
    and aborted: 30 s lost. In a 0.45 m corridor the goal keeps the corridor's heading; in a wide one it faces
    the frontier."""
    pose = (1.5, 0.5, math.pi / 2)
    narrow = [t for t in _corridor_to_a_side_frontier(0.45).targets(pose, Blacklist()) if t.kind == "frontier"]
    assert narrow and abs(wrap_angle(narrow[0].yaw - math.pi / 2)) < 0.4, narrow
    wide = [t for t in _corridor_to_a_side_frontier(1.2).targets(pose, Blacklist()) if t.kind == "frontier"]
    assert wide and wrap_angle(wide[0].yaw - math.pi / 2) < -0.3, wide  # turned towards the frontier, east
    off = [t for t in _corridor_to_a_side_frontier(0.45, 0.0).targets(pose, Blacklist()) if t.kind == "frontier"]
    assert off and wrap_angle(off[0].yaw - math.pi / 2) < -0.3, off  # the rule off (the default): it faces it


def test_approach_cells_lead_back_along_the_cheapest_way():
    from minitask5.common.gridgraph import cost_wave
    from minitask5.explorer.reach import approach_cells

    price = np.ones((20, 20))
    price[5:15, 10] = np.inf  # a wall between the start and the goal's column
    costs = cost_wave(price, 0.05, (10, 2))
    way = approach_cells(costs, (10, 18), 30)
    assert way[-1] == (10, 2) and len(way) < 30  # ends at the start
    assert all(costs[b] < costs[a] for a, b in zip([(10, 18)] + way, way))
    assert any(r < 5 or r >= 15 for r, c in way if c == 10)  # round the wall's end
    assert approach_cells(costs, (10, 2), 5) == []
    blocked = costs.copy()
    blocked[0, 0] = np.inf
    assert approach_cells(blocked, (0, 0), 5) == []


def test_the_saved_state_gives_the_same_targets_offline(tmp_path):
    """report_state.npz (explorer/state.py) rebuilds the grid, coverage, tiles, path and kept-out goals: the
    target search on it finds what the mission's found."""
    from minitask5.explorer.state import describe_state, load_state, state_bytes

    model = _corridor_to_a_side_frontier(1.2)
    model.keepout.add(np.array([[1.3, 1.0], [1.35, 1.0]]))
    model.coverage.seen[10:20, 25:35] = True
    model.add_pose((1.5, 0.5, 0.0))
    model.add_pose((1.5, 0.9, 0.0))
    pose, kept_out = (1.5, 0.9, math.pi / 2), Blacklist(((1.5, 0.3),))
    (tmp_path / "report_state.npz").write_bytes(state_bytes(model, pose, kept_out))
    again, saved_pose, saved_out = load_state(tmp_path / "report_state.npz", WorldModel(model.config))
    assert saved_pose == pose and saved_out == kept_out and again.path == model.path
    assert np.array_equal(again.keepout.mask(), model.keepout.mask())
    assert again.targets(pose, kept_out) == model.targets(pose, kept_out)
    lines = describe_state(tmp_path / "report_state.npz")
    assert lines[0].startswith("robot at (1.50, 0.90") and any(line.startswith("laser frontier at") for line in lines)


def test_a_tile_ahead_that_nothing_clears_hands_control_back_to_exploring_for_a_while():
    """In-process training seed 3 with the tuned gain weight: beside a tile and walls, neither turn nor the way
    out cleared the tile ahead; 'avoid blue tile' held the robot on the spot for 136 s and the mission ended
    'stuck'. After TILE_HOLD_LIMIT the goals (which the planner keeps off the tile) have the robot again."""
    from minitask5.explorer.behaviours import TILE_HOLD_LIMIT, TILE_QUIET_TIME

    arb = arbiter()
    arb.step(context(now=0.0, goal_state="idle"))
    names = {}
    for t in np.arange(0.1, TILE_HOLD_LIMIT + TILE_QUIET_TIME + 2.0, 0.1):
        ctx = context(now=t, tile=True, x=0.1 * t)  # driving forward, the tile ahead all the while
        ctx.turn_room = lambda angle: (False, False)
        ctx.drive_ok = lambda v, w: False
        ctx.escape = lambda: None
        names[round(t, 1)] = arb.step(ctx)[1].name
    assert names[5.0] == names[19.5] == "avoid blue tile"
    assert names[20.5] == names[TILE_HOLD_LIMIT + TILE_QUIET_TIME - 0.5] == "explore"
    assert names[TILE_HOLD_LIMIT + TILE_QUIET_TIME + 1.0] == "avoid blue tile"  # quiet is over
