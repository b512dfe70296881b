"""The design card's "roslaunch it with a prebuilt map": mission_map.launch on the training world.

The explorer starts with the whole arena known from config/maps/comp4034_training (served by
serve_map), so no laser frontier is left from the start: only the camera's unseen floor leads it
on. Once that whole floor was one target at the robot's own cell, and the mission ended after 4 s
with nothing found (issue 15); now every object must be found, once, without a collision or a tile
entry, and the mission must end by itself.
"""

import pytest

from minitask5.evaluation.scoring import score_objects
from minitask5.world import open_world

from conftest import run_mission


@pytest.fixture(scope="module")
def mission(tmp_path_factory):
    return run_mission(tmp_path_factory.mktemp("mission_map"), "mission_map.launch", "seed:=1", "time_limit:=600")


def test_with_a_prebuilt_map_every_object_is_found_once(mission):
    report, _, log = mission
    score = score_objects(open_world("comp4034_training"), report["objects"], match_radius=0.5)
    assert score.all_found and score.false_positives == 0, (report["objects"], log[-2000:])
    assert "grid seeded from" in log


def test_with_a_prebuilt_map_no_collision_no_tile_entry_and_an_end_of_its_own(mission):
    report, stats, log = mission
    assert stats["collisions"] == 0 and stats["tile_entries"] == 0, (stats["contacts"], stats["entries"])
    assert report["finished"] in ("explored", "unreachable"), log[-2000:]
    assert report["path_length_m"] > 10.0  # it drove round the arena, not ended where it started
