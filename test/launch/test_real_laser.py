"""A laser that reports "no return" as 0.0, as the TurtleBot3's LDS-01 driver does (Gazebo sends +inf).

The training world's spawn lies in a corridor whose far end is beyond the laser's 3.5 m: read as
no reading, those beams leave the corridor unmapped, no frontier is left, and the mission ended
'explored' after 7 s with nothing found. Read as no return (``~no_return_zero: auto``), the
explorer maps the corridor, drives on and finds objects.
"""
import json

import yaml

from conftest import REPO, run_launch


def test_an_lds_laser_that_sends_zeros_still_maps_and_finds(tmp_path):
    params = yaml.safe_load((REPO / "config" / "sim.yaml").read_text())
    params.update(laser_no_return_zero=True)
    (tmp_path / "sim.yaml").write_text(yaml.safe_dump(params))
    run_launch(tmp_path / "mission.log", "mission.launch", "seed:=2", "time_limit:=60",
               f"sim_params:={tmp_path / 'sim.yaml'}", f"report_path:={tmp_path / 'report.json'}",
               f"stats_path:={tmp_path / 'stats.json'}", timeout=300)
    log = (tmp_path / "mission.log").read_text(errors="replace")
    report = json.loads((tmp_path / "report.json").read_text())
    stats = json.loads((tmp_path / "stats.json").read_text())
    assert report["finished"] == "time_limit", log[-2000:]  # not 'explored' after a few seconds
    # it drives on and finds: at least the green box down the corridor (how many more within 60 s depends on
    # the machine's load through ROS: a loaded CI machine once lost 30 s at the 0.41 m gap beside that box; the
    # in-process test in test/unit/test_inprocess.py asserts two finds deterministically)
    assert report["path_length_m"] > 5.0 and len(report["objects"]) >= 1, (report, log[-4000:])
    assert stats["collisions"] == 0 and stats["tile_entries"] == 0, (stats["contacts"], stats["entries"])
