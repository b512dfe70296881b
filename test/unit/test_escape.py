"""The way out of a tight spot (navigation/escape.py) and the navigator's use of it."""
import math

import numpy as np
import pytest

from minitask5.navigation.escape import TURN_RADIUS, best_escape, drive_poses, turn_room
from minitask5.navigation.navigator import Navigator, NavigatorConfig, Status
from minitask5.navigation.safety import footprint_hits

from test_navigation_core import costmap_of, in_base, room


def outline(x0, y0, x1, y1, step=0.01):
    """Points every ``step`` m round the rectangle [x0, x1] x [y0, y1] (map frame, m)."""
    xs, ys = np.arange(x0, x1 + 1e-9, step), np.arange(y0, y1 + 1e-9, step)
    return np.concatenate([np.stack([xs, np.full_like(xs, y0)], 1), np.stack([xs, np.full_like(xs, y1)], 1),
                           np.stack([np.full_like(ys, x0), ys], 1), np.stack([np.full_like(ys, x1), ys], 1)])


# The training world's pocket below the green box where a mission sat wedged at (-0.97, -3.74):
# the box's corner 0.18 m from base_footprint, a wall 0.35 m to the right, the outer wall below.
POCKET = np.concatenate([outline(-1.616, -3.636, -1.116, -3.136), outline(-0.62, -4.654, -0.47, -1.654),
                         outline(-2.2, -4.606, 4.0, -4.456)])


def drive(pose, v, w, dt):
    x, y, yaw = pose
    if abs(w) < 1e-9:
        return x + v * dt * math.cos(yaw), y + v * dt * math.sin(yaw), yaw
    return (x + v / w * (math.sin(yaw + w * dt) - math.sin(yaw)), y - v / w * (math.cos(yaw + w * dt) - math.cos(yaw)),
            math.atan2(math.sin(yaw + w * dt), math.cos(yaw + w * dt)))


def drive_to_goal(nav, pose, walls, clearance: float, limit: float, dt: float = 0.1):
    """Close the loop: the navigator's commands drive an ideal body among ``walls`` (map points) until its goal
    ends or ``limit`` s pass, never into a wall; (last output, pose, time, messages)."""
    t, out, moves = 0.0, None, []
    while t < limit:
        out = nav.update(t, pose, in_base(walls, pose), clearance=clearance)
        if out.status != Status.ACTIVE:
            break
        moves.append(out.message)
        pose = drive(pose, out.v, out.w, dt)
        assert not footprint_hits(in_base(walls, pose), np.zeros((1, 3)), 0.0), (t, pose)
        t += dt
    return out, pose, t, moves


def test_the_turn_radius_is_the_distance_to_the_farthest_corner_of_the_waffle():
    assert math.isclose(TURN_RADIUS, math.hypot(0.064 + 0.1405, 0.153), rel_tol=1e-6)


@pytest.mark.parametrize("heading_deg", [180, 135, 90, 45, -120])
def test_a_wedged_robot_gets_a_clear_drive_toward_room_to_turn(heading_deg):
    pose = (-0.97, -3.74, math.radians(heading_deg))
    points = in_base(POCKET, pose)
    assert not footprint_hits(points, np.zeros((1, 3)), 0.0)  # it stands clear
    assert turn_room(points, np.zeros((1, 3)))[0] < 0.0  # but cannot turn on the spot
    move = best_escape(points)
    assert move is not None and move.room >= 0.0  # within two drives it can
    assert not footprint_hits(points, drive_poses(move.v, move.w, move.duration, 20), 0.01)


def test_boxed_in_on_every_side_there_is_no_way_out():
    walls = np.array([[0.12, 0.19], [0.12, -0.19], [-0.1, 0.2], [-0.1, -0.2], [0.1, 0.0], [-0.21, 0.0]])
    assert best_escape(walls) is None


def test_in_the_open_standing_still_is_best():
    assert best_escape(np.zeros((0, 2))) is None


def test_a_navigator_at_its_goal_that_cannot_turn_drives_out_and_then_turns():
    _, grid, geometry = room(size=8.0)
    nav = Navigator(costmap_of(grid, geometry), NavigatorConfig(progress_timeout=10.0, xy_goal_tolerance=0.3))
    start = (-0.97, -3.74 + 3.0, math.pi)  # the pocket, moved 3 m up into the room's free floor
    pocket = POCKET + np.array([0.0, 3.0])
    nav.set_goal(start[0], start[1], 1.5, now=0.0)  # turn to face up (2.0 rad, up and left, it reaches slowly)
    out, pose, t, moves = drive_to_goal(nav, start, pocket, clearance=0.2, limit=40.0)
    assert out.status == Status.SUCCEEDED, (out.message, pose)
    assert any(m.startswith("turning on an arc") or m.startswith("recovery: ") and m != "recovery: rotating"
               for m in moves)  # it drove: on an arc, or a backoff


def test_a_navigator_stopped_short_of_its_goal_where_it_cannot_turn_drives_on_to_the_goal_point_and_turns_there():
    """In-process training seed 3: stopped within xy_goal_tolerance in a strip too narrow to turn in, the
    navigator backed off, rotated and aborted a goal whose point, 0.23 m on, had room to turn (30 s lost)."""
    _, grid, geometry = room(size=8.0)
    nav = Navigator(costmap_of(grid, geometry), NavigatorConfig(progress_timeout=10.0, xy_goal_tolerance=0.35))
    # a corridor 0.40 m wide along x (too narrow for the waffle's 0.21 m turning circle) opening at x = 0 into a
    # room 2 m x 2 m
    corridor = np.concatenate([outline(-2.0, -0.2, 0.0, -0.2), outline(-2.0, 0.2, 0.0, 0.2)])
    walls = np.concatenate([corridor, outline(0.0, -1.0, 2.0, 1.0)])
    walls = walls[~((walls[:, 0] == 0.0) & (np.abs(walls[:, 1]) < 0.19))]  # the room's west side open to the corridor
    nav.set_goal(0.28, 0.0, math.pi / 2, now=0.0)
    out, pose, t, moves = drive_to_goal(nav, (-0.05, 0.0, 0.0), walls, clearance=1.0, limit=30.0)
    assert out.status == Status.SUCCEEDED, (out.message, pose, t)
    assert pose[0] > 0.2 and t < 6.0, (pose, t)  # 3.5 s; 10.6 s by a backoff before
    assert not any(m.startswith("recovery: ") for m in moves), sorted(set(moves))
