"""A whole mission without a roscore (evaluation/inprocess.py): the simulator core, the ROS-free mission and the
navigator core stepped in one process; the same seed gives the same mission, byte for byte."""
import json
from pathlib import Path

from minitask5.evaluation.inprocess import main, run_inprocess
from minitask5.evaluation.results import mission_result
from minitask5.evaluation.scoring import score_objects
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


def test_a_training_world_mission_in_process_finds_every_object_without_touching_a_wall_or_a_tile(tmp_path):
    # the ROS-free mission loop, simulator and navigator cores on the COMP4034 arena: seed 3 found the last
    # of its four objects at 48-100 s in the evaluation tables (the route changes with any change of the explorer's
    # choices); ended once all are found (as tune's trials are)
    world = open_world("comp4034_training")
    run_inprocess(world, tmp_path, None, seed=3, time_limit=150.0, until_found=True)
    report = json.loads((tmp_path / "report.json").read_text())
    stats = json.loads((tmp_path / "stats.json").read_text())
    score = score_objects(world, report["objects"], match_radius=0.5)
    assert score.all_found and score.false_positives == 0 and score.repeats == 0, report["objects"]
    assert stats["collisions"] == 0 and stats["tile_entries"] == 0, (stats["contacts"], stats["entries"])
    last_found = max(o["found_at_s"] for o in report["objects"])
    assert report["finished"] == "all_found" and last_found <= stats["sim_time_s"] <= last_found + 1.5


def test_the_same_seed_gives_the_same_mission_byte_for_byte(tmp_path):
    for name in ("a", "b"):
        assert main(["--world", str(ROOM), "--folder", str(tmp_path / name), "--seed", "3",
                     "--time-limit", "20"]) == 0
    for file in ("report.json", "stats.json"):
        assert (tmp_path / "a" / file).read_bytes() == (tmp_path / "b" / file).read_bytes(), file


def test_a_mission_forked_from_the_engine_server_is_the_mission_run_here_and_ends_by_its_group(tmp_path):
    """evaluate forks in-process missions from a server that has the engine imported (forked.py): the same files
    byte for byte as main() in this process, the log in the mission's file, and end_launch ends one by its group."""
    from minitask5.evaluation.forked import ForkedMission
    from minitask5.evaluation.runner import end_launch

    argv = ["--world", str(ROOM), "--seed", "3", "--time-limit", "8"]
    assert main(argv + ["--folder", str(tmp_path / "here")]) == 0
    forked = ForkedMission(argv + ["--folder", str(tmp_path / "forked")], str(tmp_path / "forked.log"))
    assert forked.wait(120) == 0 and forked.returncode == 0
    for file in ("report.json", "stats.json"):
        assert (tmp_path / "here" / file).read_bytes() == (tmp_path / "forked" / file).read_bytes(), file
    assert "mission over" in (tmp_path / "forked.log").read_text()
    long = ForkedMission(["--world", "comp4034_training", "--folder", str(tmp_path / "long"), "--time-limit", "600"],
                         str(tmp_path / "long.log"))
    assert long.poll() is None
    end_launch(long, 0)
    assert long.poll() is not None and long.poll() != 0


def test_the_real_turtlebot3_profile_runs_in_process_with_the_explorers_own_localiser(tmp_path):
    # tb3_real: LDS-01 zeros, a JPEG camera, odometry 2 % long and 3 % over-turning, nobody publishing
    # map -> odom; the explorer's scan matching must hold the pose that odometry loses
    world = open_world("comp4034_training")
    run_inprocess(world, tmp_path, None, seed=2, time_limit=60.0, profile="tb3_real")
    stats = json.loads((tmp_path / "stats.json").read_text())
    report = json.loads((tmp_path / "report.json").read_text())
    assert stats["max_odom_error_m"] > 0.15, stats  # odometry alone would have drifted this far
    # scan-to-map matching drifts too where the route enters new ground: 0.09 m on one route, 0.13 m on the
    # route of 2026-12-18 (odometry 0.28 m and 0.22 m); issue 15's note has it as a weakness to mend
    localised = stats["localisation_error"]["max_m"]
    assert localised < 0.15 and localised < 0.6 * stats["max_odom_error_m"], stats["localisation_error"]
    assert stats["collisions"] == 0 and stats["tile_entries"] == 0
    assert report["objects"], report  # objects seen through the JPEG camera, placed with the matched pose
    result = mission_result(world, "default@tb3_real", 2, tmp_path, 1.0, None, None, 60.0)
    assert result["false_positives"] == 0, result


def test_a_jpeg_round_trip_keeps_the_colours_the_blob_finder_needs():
    import numpy as np
    from minitask5.evaluation.inprocess import jpeg_round_trip
    image = np.zeros((48, 64, 3), np.uint8)
    image[:, :32] = (200, 20, 20)  # red left half
    image[:, 32:] = (20, 160, 30)  # green right half
    out = jpeg_round_trip(image, 80)
    assert out.shape == image.shape and out.dtype == np.uint8
    assert np.abs(out[8:40, 4:28].astype(int) - (200, 20, 20)).max() < 25
    assert np.abs(out[8:40, 36:60].astype(int) - (20, 160, 30)).max() < 25


def test_an_lds_laser_that_sends_zeros_maps_drives_on_and_finds_in_process(tmp_path):
    """The LDS-01 reads "no return" as 0.0; read so (``~no_return_zero: auto``) the explorer maps the spawn
    corridor, whose far end is beyond the laser's 3.5 m, drives on and finds objects within a minute. In process,
    so that how many it finds in 60 s does not hang on a loaded machine's ROS timing
    (test/launch/test_real_laser.py runs the nodes)."""
    import yaml

    config = Path(__file__).resolve().parents[2] / "config"
    sim = yaml.safe_load((config / "sim.yaml").read_text())
    sim.update(laser_no_return_zero=True)
    (tmp_path / "sim.yaml").write_text(yaml.safe_dump(sim))
    run_inprocess(open_world("comp4034_training"), tmp_path, None, seed=2, time_limit=60.0,
                  sim_params=tmp_path / "sim.yaml")
    report = json.loads((tmp_path / "report.json").read_text())
    stats = json.loads((tmp_path / "stats.json").read_text())
    assert report["finished"] == "time_limit" and report["path_length_m"] > 5.0 and len(report["objects"]) >= 2
    assert stats["collisions"] == 0 and stats["tile_entries"] == 0


def test_the_mission_benchmark_times_every_part_of_the_engine(capsys):
    """`benchmark mission`: the parts the engine steps are timed, and they account for nearly all the wall time."""
    from minitask5.bench.mission_bench import bench_mission

    figures = bench_mission(str(ROOM), 4.0, 1)
    parts = {name: value for name, value in figures.items() if name not in ("wall_s", "sim_s")}
    assert set(parts) == {"physics_s", "odom_s", "scan_s", "camera_s", "explorer_s", "navigator_s"}
    assert all(value > 0 for value in parts.values()) and sum(parts.values()) <= figures["wall_s"]
    assert 4.0 <= figures["sim_s"] <= 4.5
    assert "the target of 10 s" in capsys.readouterr().out
