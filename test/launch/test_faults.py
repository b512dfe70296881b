"""A mission through every injected fault: sensor faults in the simulator, a navigator that is late,
aborts goals and crashes mid-mission (roslaunch restarts it). The explorer's promises must hold:
no collision, no tile entry, objects found and reported, a report on disk, a clear word in the log.
"""

import pytest

from conftest import REPO, run_mission


@pytest.fixture(scope="module")
def faulty_mission(tmp_path_factory):
    out = tmp_path_factory.mktemp("faults")
    navigator_faults = out / "navigator_faults.yaml"
    navigator_faults.write_text("fault_abort_share: 0.2\nfault_abort_after: 2.0\nfault_start_delay: 5.0\n"
                                "fault_exit_after: 40.0\n")
    return run_mission(out, "mission.launch", "seed:=2", "time_limit:=150",
                       f"sim_params:={REPO / 'config' / 'faults' / 'sim_faults.yaml'}",
                       f"navigator_overrides:={navigator_faults}", "navigator_respawn:=true")


def test_no_collision_and_no_tile_entry_through_the_faults(faulty_mission):
    _, stats, _ = faulty_mission
    assert stats["collisions"] == 0, stats["contacts"]
    assert stats["tile_entries"] == 0, stats["entries"]
    faults = stats["faults"]
    assert faults["scans_dropped"] > 0 and faults["frames_dropped"] > 0 and faults["wheel_slips"] > 0, faults


def test_the_navigator_crash_is_survived_and_goals_go_to_the_restarted_one(faulty_mission):
    _, _, log = faulty_mission
    assert "injected fault: the move_base action server starts only now" in log
    crash = log.index("navigator: injected fault: exiting")
    assert "injected fault: goal aborted on purpose" in log
    after = log[crash:]
    assert "navigator: serving move_base" in after, after[:3000]  # respawned
    assert "navigator: new goal" in after.split("navigator: serving move_base", 1)[1]  # and used by the explorer


def test_objects_are_found_and_the_report_holds_them(faulty_mission):
    report, _, log = faulty_mission
    assert report["finished"] in ("explored", "unreachable", "time_limit"), log[-2000:]
    assert len(report["objects"]) >= 2, report["objects"]
    assert log.count("Found ") == len(report["objects"])
