"""Odometry drift corrected by a localiser with a lag, or never corrected: whole missions in process.

Missions on the training world with odometry ten to twenty times noisier than the default. With the lagged
localiser (map -> odom corrected every 2 s, held in between, as AMCL does) the explorer works in ``map`` and
its objects land where they are in the world, although odometry alone is off by more than the match radius.
With a map -> odom that never corrects anything (fixed at the spawn) the explorer cannot know where it is in
the world, but it must still keep its promises: no collision, no tile entry (both judged from live sensors),
and a report on disk. The in-process engine gives tf's poses as the nodes get them (evaluation/frames.py);
the explorer's own localiser, which publishes map -> odom itself, is tested through ROS in
test/launch/test_drift.py.
"""
import json
from pathlib import Path

import yaml

from minitask5.evaluation.inprocess import run_inprocess
from minitask5.evaluation.scoring import score_objects
from minitask5.world import open_world

CONFIG = Path(__file__).resolve().parents[2] / "config"
# the curvature error (wheels of unequal size) makes the error grow with every metre driven
DRIFT = {"odom_linear_noise": 0.05, "odom_angular_noise": 0.1, "odom_yaw_drift": 0.03, "odom_curvature_error": 0.05}


def drift_mission(folder: Path, localization: str, curvature: float = DRIFT["odom_curvature_error"]):
    params = yaml.safe_load((CONFIG / "sim.yaml").read_text())
    params.update(DRIFT, localization=localization, localization_period=2.0, odom_curvature_error=curvature)
    (folder / "sim.yaml").write_text(yaml.safe_dump(params))
    run_inprocess(open_world("comp4034_training"), folder / "mission", None, seed=3, time_limit=100.0,
                  sim_params=folder / "sim.yaml")
    return (json.loads((folder / "mission" / "report.json").read_text()),
            json.loads((folder / "mission" / "stats.json").read_text()))


def test_with_a_lagging_localiser_objects_are_placed_in_the_world_although_odometry_is_far_off(tmp_path):
    report, stats = drift_mission(tmp_path, "lagged", curvature=0.2)  # 2 m of driving: 0.4 m of error
    assert stats["max_odom_error_m"] > 0.5, stats  # odometry alone would misplace them
    assert len(report["objects"]) >= 3, report["objects"]
    score = score_objects(open_world("comp4034_training"), report["objects"], match_radius=0.5)
    assert score.false_positives == 0, (report["objects"], score.unmatched_reports)
    assert stats["collisions"] == 0 and stats["tile_entries"] == 0, (stats["contacts"], stats["entries"])


def test_without_any_correction_there_is_no_collision_no_tile_entry_and_a_report(tmp_path):
    report, stats = drift_mission(tmp_path, "odometry")
    assert stats["max_odom_error_m"] > 0.5, stats
    assert stats["collisions"] == 0, stats["contacts"]
    assert stats["tile_entries"] == 0, stats["entries"]
    assert report["finished"] in ("explored", "unreachable", "time_limit", "stuck"), report["finished"]
