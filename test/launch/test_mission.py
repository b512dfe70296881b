"""A whole mission in the simulator on the training world: the explorer's promises, end to end.

Runs mission.launch (sim + navigator + explorer, sim time as fast as the nodes keep up) on a
roscore of its own, then checks the report against the world file (the test may see ground
truth; the explorer never does): every object found once, within 0.5 m, in its class; no
collision; no tile entry; finished because nothing was left, before the 600 s time limit. How long the
mission takes is a benchmark (docs/benchmarks.md), not an assert: on this world it ends after 220-400 s.
"""

import pytest

from minitask5.evaluation.scoring import score_objects
from minitask5.world import open_world

from conftest import run_mission


@pytest.fixture(scope="module")
def mission(tmp_path_factory):
    out = tmp_path_factory.mktemp("mission")
    return (*run_mission(out, "mission.launch", "seed:=1", "time_limit:=600"), out)


def test_every_object_is_found_once_within_half_a_metre(mission):
    report, _, _, _ = mission
    score = score_objects(open_world("comp4034_training"), report["objects"], match_radius=0.5)
    assert score.all_found and score.false_positives == 0, (report["objects"], score.unmatched_reports)
    numbers = sorted((o["class"], o["number"]) for o in report["objects"])
    assert numbers == [("green", 1), ("green", 2), ("red", 1), ("red", 2)]


def test_no_collision_no_tile_entry(mission):
    _, stats, _, _ = mission
    assert stats["collisions"] == 0, stats["contacts"]
    assert stats["tile_entries"] == 0, stats["entries"]


def test_finished_by_itself_with_a_report_and_its_picture(mission):
    report, _, log, out = mission
    assert report["finished"] == "explored", log[-2000:]
    assert report["elapsed_s"] < 600
    assert (out / "report.png").stat().st_size > 1000
    assert log.count("Found ") >= 4 and "mission over (explored)" in log


def test_a_clean_mission_logs_no_errors(mission):
    _, _, log, _ = mission
    errors = [line for line in log.splitlines() if "[ERROR]" in line or "[FATAL]" in line or "Traceback" in line]
    assert not errors, errors[:10]
