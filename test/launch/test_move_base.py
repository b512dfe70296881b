"""The explorer driving the real ROS move_base (navfn + DWA, config/move_base/) in the simulator.

The tier runs where ``rospack find move_base`` succeeds (Ubuntu with ros-noetic-navigation, or a
source build sourced before ``tools/env.sh``) and is skipped, saying so, elsewhere. One mission on
the training world and one on each of three generated worlds whose doors have a tile beside a
jamb (0.5-0.6 m left to pass): every object found, no collision, no tile entry. move_base runs
its planners at their own rates on sim time, so the missions run at real time (about 5 min each).
"""
import json
import subprocess

import pytest

from minitask5.evaluation.scoring import score_objects
from minitask5.evaluation.worldgen import STYLES, generate_world, write_world
from minitask5.world import open_world

from conftest import run_launch

MOVE_BASE = subprocess.run(["rospack", "find", "move_base"], capture_output=True).returncode == 0
pytestmark = pytest.mark.skipif(not MOVE_BASE, reason=(
    "move_base is not installed (rospack find move_base failed): the real-navigation tier needs the ROS "
    "navigation stack (Ubuntu: apt install ros-noetic-navigation; Debian: build it from source, see "
    "docs/real_robot.md)"))
WORLDS = [("comp4034_training", 1), ("passages_2", 1), ("passages_4", 1), ("passages_6", 1)]


@pytest.mark.parametrize("name, seed", WORLDS)
def test_the_explorer_on_move_base_finds_everything_without_touching_a_wall_or_a_tile(name, seed, tmp_path):
    if name.startswith("passages_"):
        world, data = generate_world(int(name.split("_")[1]), name, STYLES["passages"])
        path = write_world(data, tmp_path / f"{name}.yaml")
    else:
        world, path = open_world(name), name
    finished = run_launch(tmp_path / "mission.log", "mission_move_base.launch", f"world:={path}", f"seed:={seed}",
                          "time_limit:=600", f"report_path:={tmp_path / 'report.json'}",
                          f"stats_path:={tmp_path / 'stats.json'}", timeout=900)
    log = (tmp_path / "mission.log").read_text(errors="replace")
    assert finished and (tmp_path / "report.json").exists(), log[-3000:]
    report = json.loads((tmp_path / "report.json").read_text())
    stats = json.loads((tmp_path / "stats.json").read_text())
    assert stats["collisions"] == 0, stats["contacts"]
    assert stats["tile_entries"] == 0, stats["entries"]
    score = score_objects(world, report["objects"], match_radius=0.5)
    assert score.all_found and score.false_positives == 0, (report["finished"], report["objects"])
