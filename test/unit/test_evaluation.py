"""Mission results and summaries from hand-made mission folders (no ROS)."""
import json
import math

import numpy as np
import pytest

from minitask5.evaluation.cli import parse_args
from minitask5.evaluation.picture import mission_picture
from minitask5.evaluation.results import laser_coverage, mission_result, succeeded
from minitask5.evaluation.summary import markdown, summarise
from minitask5.maps import rasterize_world, save_map
from minitask5.world import open_world, resolve_world_path

WORLD = open_world("comp4034_training")


def mission_folder(tmp_path, objects, finished="explored", collisions=0, explored=True):
    tmp_path.mkdir(parents=True, exist_ok=True)
    report = {"finished": finished, "elapsed_s": 300.0, "path_length_m": 40.0, "camera_coverage": 0.9,
              "objects": objects, "path": [[-1.5, 4.2], [0.0, 0.0]]}
    (tmp_path / "report.json").write_text(json.dumps(report))
    stats = {"collisions": collisions, "tile_entries": 0,
             "contacts": [{"time": 1.0, "x": 0.0, "y": 0.0, "what": "wall"}] * collisions, "entries": []}
    (tmp_path / "stats.json").write_text(json.dumps(stats))
    if explored:
        save_map(rasterize_world(WORLD, 0.05), tmp_path, "report_map")
    return tmp_path


def true_reports(times=(50.0, 60.0, 70.0, 80.0)):
    return [{"class": o.kind, "number": 1, "x": o.center[0] + 0.1, "y": o.center[1], "found_at_s": t}
            for o, t in zip(WORLD.objects, times)]


def test_a_perfect_mission_scores_every_figure(tmp_path):
    result = mission_result(WORLD, "default", 3, mission_folder(tmp_path, true_reports()), 120.0, 50.0)
    assert result["finished"] == "explored" and result["error"] is None
    assert result["objects_found"] == 4 and result["false_positives"] == 0
    assert result["time_to_all_objects_s"] == 80.0 and result["oracle_time_s"] == 50.0
    assert result["coverage"] > 0.99  # the true map itself was "explored"
    assert result["max_localisation_error_m"] == pytest.approx(0.1)
    assert succeeded(result)


def test_a_missing_object_a_repeat_and_a_collision_fail_the_mission(tmp_path):
    reports = true_reports()[:3] + [dict(true_reports()[0], found_at_s=90.0)]  # the first one twice, one missed
    result = mission_result(WORLD, "default", 1, mission_folder(tmp_path, reports, collisions=1), 100.0, 50.0)
    assert result["objects_found"] == 3 and result["false_positives"] == 1 and result["repeats"] == 1
    assert result["time_to_all_objects_s"] is None and result["collisions"] == 1
    assert not succeeded(result)


def test_a_mission_without_files_is_an_error_with_the_reason(tmp_path):
    result = mission_result(WORLD, "default", 1, tmp_path, 5.0, None)
    assert result["finished"] == "error" and "no readable report" in result["error"]
    assert not succeeded(result)
    given = mission_result(WORLD, "default", 1, tmp_path, 5.0, None, error="still running after 1200 s")
    assert given["error"] == "still running after 1200 s"


def test_laser_coverage_counts_the_reachable_free_area_seen():
    truth = rasterize_world(WORLD, 0.05)
    half = truth.data.copy()
    half[:, : half.shape[1] // 2] = -1
    from minitask5.maps import GridMap
    share = laser_coverage(WORLD, GridMap(half, truth.resolution, truth.origin))
    assert 0.2 < share < 0.8
    assert laser_coverage(WORLD, None) == 0.0


def test_a_mission_that_ends_by_itself_with_floor_unseen_is_a_premature_end_listed_apart(tmp_path):
    from minitask5.maps import GridMap

    truth = rasterize_world(WORLD, 0.05)
    half = truth.data.copy()
    half[:, : half.shape[1] // 2] = -1  # the west half never seen by the laser
    folder = mission_folder(tmp_path / "early", true_reports(), explored=False)
    save_map(GridMap(half, truth.resolution, truth.origin), folder, "report_map")
    early = mission_result(WORLD, "default", 1, folder, 100.0, 50.0)
    assert early["unseen_laser_m2"] > 5.0 and early["premature"] and not succeeded(early)  # all found, yet failed
    limited = mission_result(WORLD, "default", 2, mission_folder(tmp_path / "limit", true_reports(),
                                                                 finished="time_limit", explored=False), 100.0, 50.0)
    save_map(GridMap(half, truth.resolution, truth.origin), tmp_path / "limit", "report_map")
    assert not mission_result(WORLD, "default", 2, tmp_path / "limit", 100.0, 50.0)["premature"]  # stopped, not ended
    full = mission_result(WORLD, "default", 3, mission_folder(tmp_path / "full", true_reports()), 100.0, 50.0)
    assert full["unseen_laser_m2"] < 1.0 and not full["premature"]
    blind = json.loads((tmp_path / "full" / "report.json").read_text())
    blind.update(camera_coverage=0.5, mapped_free_m2=40.0)  # the camera missed 20 m^2 of mapped floor
    (tmp_path / "full" / "report.json").write_text(json.dumps(blind))
    camera = mission_result(WORLD, "default", 4, tmp_path / "full", 100.0, 50.0)
    assert camera["unseen_camera_m2"] == 20.0 and camera["premature"]
    blind.update(camera_unseen_m2=0.4)  # the explorer's own count of drivable floor it did not see
    (tmp_path / "full" / "report.json").write_text(json.dumps(blind))
    assert mission_result(WORLD, "default", 4, tmp_path / "full", 100.0, 50.0)["unseen_camera_m2"] == 0.4
    summary = summarise([early, limited, full, camera])
    assert [(e["seed"], e["finished"]) for e in summary["premature"]] == [(1, "explored"), (4, "explored")]
    text = markdown(summary)
    assert "## Premature ends" in text and "| comp4034_training | default | 4 | explored |" in text


def test_summary_compares_policies_with_the_original_and_the_oracle(tmp_path):
    results = []
    for policy, times in (("default", (40.0, 50.0, 60.0, 70.0)), ("original", (60.0, 80.0, 100.0, 140.0))):
        for seed in (1, 2):
            folder = mission_folder(tmp_path / policy / str(seed), true_reports(times))
            results.append(mission_result(WORLD, policy, seed, folder, 100.0, 50.0))
    summary = summarise(results)
    default = next(g for g in summary["per_world"] if g["policy"] == "default")
    assert default["success_rate"] == 1.0 and default["time_to_all_objects_s"]["mean"] == 70.0
    assert default["time_vs_original"] == pytest.approx(0.5) and default["time_vs_oracle"] == pytest.approx(1.4)
    assert {g["scope"] for g in summary["per_policy"]} == {"all"}
    text = markdown(summary, "evaluate --seeds 2")
    assert "| comp4034_training | default | 2 | 100 % | 8/8 | 70.0 ± 0.0 | 0.50 | 0.50 | 1.40 |" in text


def test_a_mission_that_misses_an_object_counts_at_its_time_limit_in_the_second_comparison(tmp_path):
    ours = mission_folder(tmp_path / "d", true_reports((40.0, 50.0, 60.0, 70.0)))
    results = [mission_result(WORLD, "default", 1, ours, 100.0, 50.0, time_limit_s=600.0)]
    for seed, times in ((1, (60.0, 80.0, 100.0, 140.0)), (2, (60.0, 80.0, 100.0))):  # seed 2 misses one object
        folder = mission_folder(tmp_path / "o" / str(seed), true_reports(times))
        results.append(mission_result(WORLD, "original", seed, folder, 100.0, 50.0, time_limit_s=600.0))
    default = next(g for g in summarise(results)["per_world"] if g["policy"] == "default")
    assert default["time_vs_original"] == pytest.approx(0.5)  # 70 / 140: only the mission that found all
    assert default["time_vs_original_at_limit"] == pytest.approx(70.0 / 370.0, abs=1e-3)  # 70 / mean(140, 600)


def test_the_picture_shows_world_path_objects_and_collisions(tmp_path):
    folder = mission_folder(tmp_path, true_reports(), collisions=1)
    report = json.loads((folder / "report.json").read_text())
    stats = json.loads((folder / "stats.json").read_text())
    image = mission_picture(WORLD, None, report, stats)
    assert image.ndim == 3 and image.shape[2] == 3
    assert (np.all(image == (200, 60, 200), axis=2)).any()  # the path
    assert (np.all(image == (40, 40, 220), axis=2)).any() and (np.all(image == (40, 170, 40), axis=2)).any()


def test_command_line_checks_policies_and_defaults_to_the_training_world():
    args = parse_args(["--policy", "original", "--policy", "explore_lite"])
    assert args.world == ["comp4034_training"] and args.policy == ["original", "explore_lite"]
    with pytest.raises(SystemExit):
        parse_args(["--policy", "no_such_policy"])
    assert math.isclose(parse_args([]).time_limit, 600.0)


def test_a_real_turtlebot3_mission_starts_the_explorer_at_the_spawn_and_names_its_profile(tmp_path):
    from minitask5.evaluation.runner import MissionSpec, launch_command, policy_name

    spec = MissionSpec(WORLD, tmp_path / "w.yaml", "default", 1, tmp_path / "m", profile="tb3_real")
    command = launch_command(spec, 11311)
    spawn = WORLD.robot_pose
    assert "profile:=tb3_real" in command and f"initial_pose_x:={spawn.x}" in command
    assert f"initial_pose_a:={spawn.yaw}" in command and spec.name == "default@tb3_real"
    gazebo = launch_command(MissionSpec(WORLD, tmp_path / "w.yaml", "default", 1, tmp_path / "m"), 11311)
    assert not any(a.startswith(("profile:=", "initial_pose")) for a in gazebo)
    assert policy_name("original") == "original" and parse_args(["--profile", "tb3_real"]).profile == "tb3_real"


def test_the_in_process_engine_runs_either_profile_and_a_prebuilt_map_but_not_a_real_time_speed(tmp_path):
    from minitask5.evaluation.runner import MissionSpec, inprocess_command, inprocess_problem

    real = MissionSpec(WORLD, tmp_path / "w.yaml", "default", 2, tmp_path / "m", profile="tb3_real", engine="inprocess")
    command = inprocess_command(real)
    assert command[command.index("--profile") + 1] == "tb3_real" and command[command.index("--seed") + 1] == "2"
    assert "--prebuilt-map" not in command and inprocess_problem(0.0) is None
    assert "--prebuilt-map" in inprocess_command(MissionSpec(WORLD, tmp_path / "w.yaml", "default", 1, tmp_path / "m",
                                                             prebuilt_map=True, engine="inprocess"))
    assert "--speed 0" in inprocess_problem(1.0)
    with pytest.raises(ValueError):
        inprocess_command(MissionSpec(WORLD, tmp_path / "w.yaml", "default", 1, tmp_path / "m", speed=1.0))


def test_a_prebuilt_map_mission_runs_mission_map_launch_with_the_worlds_map(tmp_path):
    from minitask5.evaluation.runner import MissionSpec, launch_command
    from minitask5.maps import load_map

    spec = MissionSpec(WORLD, tmp_path / "w.yaml", "default", 1, tmp_path / "m", prebuilt_map=True)
    (tmp_path / "m").mkdir()
    command = launch_command(spec, 11311)
    assert command[4] == "mission_map.launch" and spec.name == "default+map"
    served = load_map(next(a.split(":=", 1)[1] for a in command if a.startswith("map:=")))
    assert served.resolution == 0.05 and (served.data == 100).sum() > 1000  # the arena's walls
    assert parse_args(["--prebuilt-map"]).prebuilt_map
    with pytest.raises(SystemExit):
        parse_args(["--prebuilt-map", "--navigator-params", "config/faults/navigator_faults.yaml"])


def test_package_files_are_found_in_the_source_tree_and_a_missing_one_is_named(tmp_path):
    import pytest

    from minitask5.common.files import package_path

    assert (package_path("config") / "explorer.yaml").is_file()
    with pytest.raises(FileNotFoundError, match="no_such_folder: not in the package"):
        package_path("no_such_folder")


def test_a_mission_ended_by_the_evaluators_ctrl_c_is_no_result_and_resume_runs_it_again(tmp_path):
    """Ctrl-C on evaluate ended the running missions, and each left a result.json (an error, or the report of half
    a mission) that --resume then took as the mission's result."""
    import threading
    import time as clock

    from minitask5.evaluation import runner
    from minitask5.evaluation.cli import earlier_result
    from minitask5.evaluation.runner import MissionSpec, end_all_running, run_mission

    # the training world: minutes of wall time even in process (the small room's whole mission took about a second
    # on an idle machine, and once ended before the second below was up)
    world = open_world("comp4034_training")
    spec = MissionSpec(world, resolve_world_path("comp4034_training"), "default", 1, tmp_path / "m",
                       time_limit=600.0, engine="inprocess")
    out = {}
    worker = threading.Thread(target=lambda: out.update(run_mission(spec, None)))
    worker.start()
    deadline = clock.monotonic() + 60.0
    while not runner._running and clock.monotonic() < deadline:  # under load the process starts late
        clock.sleep(0.05)
    clock.sleep(1.0)  # under way, far from its end
    assert end_all_running() == 1
    worker.join(60)
    assert not runner._ended  # only that mission was marked: the next one runs as usual
    assert out["interrupted"] and not (tmp_path / "m" / "result.json").exists()
    assert earlier_result(spec) is None  # so --resume runs it again


def test_unseen_floor_is_where_the_laser_never_looked_when_the_simulator_says_not_a_map_a_few_cm_off(tmp_path):
    """With nothing but the explorer correcting drift its map may lie a few cm off the world: measured on
    that map, a strip along a wall is "unseen". The simulator's record of where the beams went is not."""
    from minitask5.maps import GridMap
    from minitask5.sim.coverage import LaserCoverage, world_geometry

    truth = rasterize_world(WORLD, 0.05)
    shifted = GridMap(truth.data, truth.resolution, (truth.origin[0] - 0.4, truth.origin[1]))  # 0.4 m west
    folder = mission_folder(tmp_path / "shifted", true_reports())
    save_map(shifted, folder, "report_map")
    coverage = LaserCoverage(world_geometry(WORLD))
    coverage.seen[:] = True  # the beams crossed every cell
    stats = json.loads((folder / "stats.json").read_text())
    (folder / "stats.json").write_text(json.dumps({**stats, "laser_seen": coverage.as_dict()}))
    result = mission_result(WORLD, "default", 1, folder, 100.0, 50.0)
    assert result["unseen_map_m2"] > 1.0  # the strip along the east walls, on the map alone
    assert result["unseen_laser_m2"] == 0.0 and not result["premature"] and succeeded(result)

    coverage.seen[:, : coverage.seen.shape[1] // 2] = False  # the west half never looked at
    (folder / "stats.json").write_text(json.dumps({**stats, "laser_seen": coverage.as_dict()}))
    early = mission_result(WORLD, "default", 1, folder, 100.0, 50.0)
    assert early["unseen_laser_m2"] > 5.0 and early["premature"]

    (folder / "stats.json").write_text(json.dumps({**stats, "laser_seen": {"resolution": 0.05}}))
    broken = mission_result(WORLD, "default", 1, folder, 100.0, 50.0)
    assert broken["finished"] == "error" and "laser_seen" in broken["error"]


def test_missions_interrupted_hand_over_what_finished_once_and_say_how_many_were_ended(monkeypatch, tmp_path):
    """evaluate and tune share one pool (runner.run_missions): Ctrl-C arriving while a result is taken hands over
    every other finished mission once, never an ended one, and says how many were running."""
    from pathlib import Path

    import pytest

    from minitask5.evaluation import runner
    from minitask5.evaluation.runner import MissionSpec, MissionsInterrupted, run_missions

    room = Path(__file__).resolve().parents[1] / "data" / "worlds" / "room_red_ahead.yaml"
    world = open_world(str(room))
    specs = [MissionSpec(world, room, "default", seed, tmp_path / str(seed), time_limit=10.0) for seed in (1, 2, 3)]
    import threading
    import time as clock

    returned = threading.Semaphore(0)

    def fake_mission(spec, oracle):  # seed 3 is the one Ctrl-C ended
        returned.release()
        return {"world": spec.world.name, "policy": spec.name, "seed": spec.seed, "interrupted": spec.seed == 3}
    monkeypatch.setattr(runner, "run_mission", fake_mission)
    monkeypatch.setattr(runner, "end_all_running", lambda: 1)
    taken = []

    def take(result):
        taken.append(result["seed"])
        if len(taken) == 1:
            for _ in specs:
                returned.acquire(timeout=10.0)
            clock.sleep(0.1)  # each future is done a moment after its mission returns
            raise KeyboardInterrupt

    with pytest.raises(MissionsInterrupted) as interrupted:
        run_missions(specs, {world.name: 1.0}, 3, on_result=take)
    assert interrupted.value.ended == 1
    assert sorted(taken[1:]) == sorted({1, 2} - {taken[0]})  # each finished one once; the ended one never after


def test_missions_started_at_once_never_get_the_same_master_port():
    """--jobs 2 on scenario_retry: the kernel gave two missions starting together the same free port, and the
    second roslaunch failed ("port ... is already in use"). Ports handed out are never handed out again."""
    from concurrent.futures import ThreadPoolExecutor

    from minitask5.evaluation.runner import free_port

    with ThreadPoolExecutor(max_workers=8) as pool:
        ports = list(pool.map(lambda _: free_port(), range(600)))
    assert len(set(ports)) == len(ports)


def test_the_engines_benchmark_compares_missions_and_the_mean_times():
    from minitask5.bench.engines_bench import compare

    def result(found, time, finished="explored", total=1):
        return {"objects_found": found, "objects_total": total, "finished": finished, "collisions": 0,
                "tile_entries": 0, "false_positives": 0, "premature": False, "time_to_all_objects_s": time}

    ros = {("a", 1): result(1, 30.0), ("a", 2): result(1, 20.0), ("b", 1): result(0, None)}
    inprocess = {("a", 1): result(1, 20.0), ("a", 2): result(1, 20.0), ("b", 1): result(1, 10.0)}
    lines, ratio, differ = compare(ros, inprocess)
    assert ratio == 50.0 / 40.0 and differ == 1  # b: found nothing through ROS; its time counts in neither mean
    assert len(lines) == 5 and lines[-1].endswith("| NO |") and "1/1, explored, 30.0" in lines[2]


def test_two_runs_of_a_table_compare_policy_by_policy_over_the_missions_both_hold(tmp_path):
    from minitask5.bench.engines_bench import compare_tables

    def write(folder, world, policy, seed, found, time):
        path = tmp_path / folder / world / policy / str(seed)
        path.mkdir(parents=True)
        path.joinpath("result.json").write_text(json.dumps({
            "world": world, "policy": policy, "seed": seed, "objects_found": found, "objects_total": 1,
            "finished": "explored", "collisions": 0, "tile_entries": 0, "false_positives": 0, "premature": False,
            "time_to_all_objects_s": time}))

    for seed, ros_time in ((1, 30.0), (2, 20.0), (3, 40.0)):  # the ROS run was cut short: no seed 3 in process
        write("ros", "w", "default", seed, 1, ros_time)
    for seed in (1, 2):
        write("inprocess", "w", "default", seed, 1, 25.0)
    write("inprocess", "w", "original", 1, 1, 25.0)  # a policy only one run holds is left out
    lines = compare_tables(tmp_path / "ros", tmp_path / "inprocess")
    assert lines[0] == "## default: 2 missions in both" and not any("original" in line for line in lines)
    assert "success: ROS 2/2, in process 2/2; mean time to all objects, ROS / in process: 1.00" in lines[2]
