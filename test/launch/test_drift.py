"""Odometry drift with no localiser at all, through ROS: the explorer localises itself.

A mission on the training world with odometry ten to twenty times noisier than the default and no map -> odom
from anyone (a real TurtleBot3 without a map or SLAM): the explorer matches its scans to its own map and
publishes map -> odom itself; objects land within 0.5 m, none twice. The lagged localiser and a correction that
never comes are whole missions in process (test/unit/test_drift_in_process.py).
"""
import json

import pytest
import yaml

from minitask5.evaluation.scoring import score_objects
from minitask5.world import open_world

from conftest import REPO, run_launch

# the random walk alone left odometry only 0.15 m off in one CI run (its draws depend on when the robot moves);
# the curvature error (wheels of unequal size) makes the error grow with every metre driven
DRIFT = {"odom_linear_noise": 0.05, "odom_angular_noise": 0.1, "odom_yaw_drift": 0.03, "odom_curvature_error": 0.05,
         "seed": 3}


def drift_mission(tmp_path_factory, localization: str, *args: str):
    out = tmp_path_factory.mktemp(f"drift_{localization}")
    params = yaml.safe_load((REPO / "config" / "sim.yaml").read_text())
    params.update(DRIFT, localization=localization)
    (out / "sim.yaml").write_text(yaml.safe_dump(params))
    run_launch(out / "mission.log", "mission.launch", "seed:=3", "time_limit:=150", f"sim_params:={out / 'sim.yaml'}",
               f"report_path:={out / 'report.json'}", f"stats_path:={out / 'stats.json'}", *args, timeout=600)
    text = (out / "mission.log").read_text(errors="replace")
    assert (out / "report.json").exists(), text[-3000:]
    return json.loads((out / "report.json").read_text()), json.loads((out / "stats.json").read_text()), text


@pytest.fixture(scope="module")
def own(tmp_path_factory):
    spawn = open_world("comp4034_training").robot_pose
    return drift_mission(tmp_path_factory, "none", f"initial_pose_x:={spawn.x}", f"initial_pose_y:={spawn.y}",
                         f"initial_pose_a:={spawn.yaw}")


def test_without_a_localiser_the_explorer_localises_itself_and_places_objects_once(own):
    report, stats, log = own
    assert "localising by scan matching" in log and stats["max_odom_error_m"] > 0.5, stats
    assert len(report["objects"]) >= 2, log[-2000:]
    score = score_objects(open_world("comp4034_training"), report["objects"], match_radius=0.5)
    assert score.false_positives == 0, (report["objects"], score.unmatched_reports)  # none misplaced, none twice
    assert stats["collisions"] == 0 and stats["tile_entries"] == 0, (stats["contacts"], stats["entries"])
