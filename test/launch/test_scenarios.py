"""Issue 15's scenarios as whole missions (mission.launch) on small worlds of test/data/worlds/scenario_*.yaml.

- slit: the robot starts wedged in a corner where it cannot turn; the room beyond a 0.25 m slit is
  named as unreached ("no way in wide enough for the body") and the mission ends ``unreachable``.
- pocket: the only way to an object is a 0.5 m strip between a tile and a wall, which the body passes
  and the swept radius does not: the robot goes in, finds it, and comes out, never on the tile, and
  names no room behind the box at the pocket's end.
- retry: a navigator that aborts the first goal it accepts more than 1.0 m away (one behind a 0.5 m
  gap): the failure is kept for a later try, not for good, and the room behind the gap is searched.

Where the robot drove in before the tile was mapped (the band yields on the driven cells) is tested on
the cores (test/unit/test_driven.py): a mission cannot be made to meet a tile only after passing it.
"""
import math
from pathlib import Path

import pytest
import yaml

from minitask5.evaluation.scoring import score_objects
from minitask5.explorer.behaviours import NO_WAY_IN
from minitask5.navigation.escape import TURN_RADIUS
from minitask5.world import open_world

from conftest import run_mission

WORLDS = Path(__file__).resolve().parents[1] / "data" / "worlds"


def scenario(tmp_path_factory, name, explorer=None, navigator=None, time_limit=400):
    out = tmp_path_factory.mktemp(name)
    args = [f"world:={WORLDS / (name + '.yaml')}", "seed:=1", f"time_limit:={time_limit}"]
    for node, params in (("explorer", explorer), ("navigator", navigator)):
        if params:
            (out / f"{node}.yaml").write_text(yaml.safe_dump(params))
            args.append(f"{node}_overrides:={out / (node + '.yaml')}")
    report, stats, log = run_mission(out, "mission.launch", *args)
    return report, stats, log, open_world(str(WORLDS / (name + ".yaml")))


def assert_safe_and_right(report, stats, world):
    assert stats["collisions"] == 0, stats["contacts"]
    assert stats["tile_entries"] == 0, stats["entries"]
    score = score_objects(world, report["objects"], match_radius=0.5)
    assert score.all_found and score.false_positives == 0, (report["objects"], score.unmatched_reports)


@pytest.fixture(scope="module")
def slit(tmp_path_factory):
    return scenario(tmp_path_factory, "scenario_slit")


@pytest.fixture(scope="module")
def pocket(tmp_path_factory):
    return scenario(tmp_path_factory, "scenario_pocket")


@pytest.fixture(scope="module")
def retry(tmp_path_factory):
    return scenario(tmp_path_factory, "scenario_retry",
                    navigator={"fault_abort_first": 1, "fault_abort_min_distance": 1.0, "fault_abort_after": 1.0})


def test_a_wedged_robot_frees_itself_and_names_the_room_it_cannot_enter(slit):
    report, stats, log, world = slit
    assert_safe_and_right(report, stats, world)
    # free: base_footprint (0.1065 m from the wall at the start) got further from it than the turn radius
    # (0.255 m) plus the safety margin, where it can turn on the spot
    assert max(x for x, _ in report["path"]) > TURN_RADIUS + 0.03, log[-3000:]
    assert report["finished"] == "unreachable", log[-3000:]
    beyond = [u for u in report["unreached"] if u["x"] > 3.1]
    assert beyond and all(u["why"] == NO_WAY_IN for u in report["unreached"]), report["unreached"]
    assert report["camera_unseen_m2"] < 1.0, log[-3000:]  # its own room searched; the other not counted
    assert "unreached:" in log


def test_a_pocket_behind_a_half_metre_strip_beside_a_tile_is_searched(pocket):
    report, stats, log, world = pocket
    assert_safe_and_right(report, stats, world)  # the box at the end of the pocket, and never on the tile
    assert report["finished"] == "explored" and report["unreached"] == [], log[-3000:]
    assert any(y < -2.0 for _, y in report["path"]), report["path"]  # round the corner of the L
    assert report["camera_unseen_m2"] < 1.0


def test_a_goal_behind_a_gap_that_failed_once_is_kept_for_later_and_the_room_is_searched(retry):
    report, stats, log, world = retry
    assert_safe_and_right(report, stats, world)  # the hydrant is in the room behind the gap
    assert "move_base aborted it: tried again in" in log, log[-3000:]
    assert report["finished"] == "explored" and report["unreached"] == [], log[-3000:]
    assert any(x > 2.5 for x, _ in report["path"]), report["path"]  # through the gap, toward the wall's end
    assert math.isfinite(report["elapsed_s"])
