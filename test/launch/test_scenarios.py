"""Issue 15's scenarios as whole missions (mission.launch) on small worlds of test/data/worlds/scenario_*.yaml.

- retry: a navigator that aborts the first goal it accepts more than 1.5 m away (one behind a 0.5 m
  gap): the failure is kept for a later try, not for good, and the room behind the gap is searched.

Where the robot drove in before the tile was mapped (the band yields on the driven cells) is tested on
the cores (test/unit/test_driven.py): a mission cannot be made to meet a tile only after passing it.
scenario_slit.yaml (a wedged start, a room behind a slit) and scenario_pocket.yaml (a pocket behind a 0.5 m
tile strip) are not run yet: missions on them still fail now and then (a start wedged against a wall that
is not always left; a closed region named behind the box at the pocket's end), see issue 15's notes.
"""
import math
from pathlib import Path

import pytest
import yaml

from minitask5.evaluation.scoring import score_objects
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
def retry(tmp_path_factory):
    return scenario(tmp_path_factory, "scenario_retry",
                    navigator={"fault_abort_first": 1, "fault_abort_min_distance": 1.5, "fault_abort_after": 1.0})


def test_a_goal_behind_a_gap_that_failed_once_is_kept_for_later_and_the_room_is_searched(retry):
    report, stats, log, world = retry
    assert_safe_and_right(report, stats, world)  # the hydrant is in the room behind the gap
    assert "move_base aborted it: tried again in" in log, log[-3000:]
    assert report["finished"] == "explored" and report["unreached"] == [], log[-3000:]
    assert any(x > 2.3 for x, _ in report["path"]), report["path"]  # it drove through the gap
    assert math.isfinite(report["elapsed_s"])
