"""An exception in a decision cycle ends that cycle, not the node: the mission goes on.

A mission on the training world with faults injected on purpose: the explorer's cycle raises every
5 s of sim time, the navigator's every 3 s and the simulator's loop every 7 s. Each failure is logged
with its traceback, the robot is held for that cycle, and the next one runs: the explorer still
finds objects, the mission reaches its time limit by itself, and report.json and the simulator's
statistics count the failures. (Before, the first exception ended rospy's timer thread and with it
every decision: the node stayed listed but never decided, beat or reported again.)
"""
import json

import yaml

from conftest import REPO, run_launch


def test_a_mission_whose_nodes_raise_now_and_then_goes_on_and_counts_the_failures(tmp_path):
    sim = yaml.safe_load((REPO / "config" / "sim.yaml").read_text())
    sim["fault_error_every"] = 7.0
    (tmp_path / "sim.yaml").write_text(yaml.safe_dump(sim))
    (tmp_path / "explorer.yaml").write_text("fault_error_every: 5.0\n")
    (tmp_path / "navigator.yaml").write_text("fault_error_every: 3.0\n")
    finished = run_launch(tmp_path / "mission.log", "mission.launch", "seed:=1", "time_limit:=90",
                          f"sim_params:={tmp_path / 'sim.yaml'}", f"explorer_overrides:={tmp_path / 'explorer.yaml'}",
                          f"navigator_overrides:={tmp_path / 'navigator.yaml'}",
                          f"report_path:={tmp_path / 'report.json'}", f"stats_path:={tmp_path / 'stats.json'}",
                          timeout=400)
    log = (tmp_path / "mission.log").read_text(errors="replace")
    assert finished, log[-3000:]
    report = json.loads((tmp_path / "report.json").read_text())
    stats = json.loads((tmp_path / "stats.json").read_text())
    assert report["finished"] == "time_limit", log[-3000:]  # its cycle kept running to the limit
    assert report["errors"]["count"] >= 15 and "injected fault" in report["errors"]["last"], report["errors"]
    assert stats["errors"]["count"] >= 10, stats["errors"]
    for node in ("explorer", "navigator", "sim"):
        assert f"{node}: a decision cycle failed" in log and "Traceback" in log, node
    assert len(report["objects"]) >= 2 and stats["collisions"] == 0 and stats["tile_entries"] == 0
