"""A whole mission without a roscore (evaluation/inprocess.py): the simulator core, the ROS-free mission and the
navigator core stepped in one process; the same seed gives the same mission, byte for byte."""
import json
from pathlib import Path

from minitask5.evaluation.inprocess import main, run_inprocess
from minitask5.evaluation.results import mission_result
from minitask5.world import open_world

ROOM = Path(__file__).resolve().parents[1] / "data" / "worlds" / "room_red_ahead.yaml"


def test_a_whole_mission_runs_in_process_finds_the_object_and_ends_by_itself(tmp_path):
    world = open_world(str(ROOM))
    run_inprocess(world, tmp_path, None, seed=1, time_limit=120.0)
    report = json.loads((tmp_path / "report.json").read_text())
    stats = json.loads((tmp_path / "stats.json").read_text())
    assert report["finished"] == "explored", report
    assert [o["class"] for o in report["objects"]] == ["red"]
    assert stats["collisions"] == 0 and stats["tile_entries"] == 0
    assert (tmp_path / "report.png").exists() and (tmp_path / "report_map.yaml").exists()
    result = mission_result(world, "default", 1, tmp_path, 1.0, None, None, 120.0)
    assert result["objects_found"] == 1 and result["error"] is None


def test_the_same_seed_gives_the_same_mission_byte_for_byte(tmp_path):
    for name in ("a", "b"):
        assert main(["--world", str(ROOM), "--folder", str(tmp_path / name), "--seed", "3",
                     "--time-limit", "20"]) == 0
    for file in ("report.json", "stats.json"):
        assert (tmp_path / "a" / file).read_bytes() == (tmp_path / "b" / file).read_bytes(), file
