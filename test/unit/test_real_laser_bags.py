"""The occupancy grid ingests real Hokuyo scans recorded on a Pioneer (shared/realdata/bags).

726 beams over 255 degrees, range_min 0.02 m, about 7 % of readings below range_min and
11-23 % inf/NaN; poses on /pose (odom -> base_link, the laser at base_link), with scan stamps
lagging the odometry by about 0.12 s. Reading a bag needs no roscore.
"""
from pathlib import Path

import numpy as np
import pytest

from ros_modules import ros_module

ros_module("rosbag")  # a test dependency: skipped only in the tier without ROS
from minitask5.ros import bags  # noqa: E402

BAGS = Path(__file__).resolve().parents[1] / "data" / "bags"


def read_bag(name):
    return bags.read_scans_and_poses(str(BAGS / name))


def build_grid(scans, track, offset, every=1):
    return bags.grid_from_scans(scans, track, offset, every)


@pytest.mark.parametrize("name, scans_expected", [("pioneer_hokuyo_corridor.bag", 664),
                                                  ("pioneer_hokuyo_room.bag", 265)])
def test_grid_ingests_a_real_hokuyo_bag(name, scans_expected):
    from minitask5.scan import classify_scan

    scans, track = read_bag(name)
    assert len(scans) == scans_expected and len(scans[0].ranges) == 726
    ranges = np.asarray(scans[0].ranges, dtype=float)
    classified = classify_scan(ranges, scans[0].angle_min, scans[0].angle_increment, scans[0].range_min,
                               scans[0].range_max)
    below = np.count_nonzero(np.isfinite(ranges) & (ranges < scans[0].range_min))
    assert below > 0 and len(classified.hits) + len(classified.no_return_angles) + below <= ranges.size
    grid, used = build_grid(scans, track, offset=0.0)
    assert used >= scans_expected - 2  # scans are paired with interpolated poses
    observed = int(grid.observed.sum())
    occupied, free = int(grid.occupied().sum()), int(grid.free().sum())
    assert 500 < occupied < 0.25 * observed and free > 0.6 * observed
    uncertain = observed - occupied - free
    assert uncertain < 0.2 * observed  # mostly decided cells (corridor 7 %, room 18 % measured)


def test_pairing_with_the_wrong_time_offset_smears_the_walls():
    scans, track = read_bag("pioneer_hokuyo_corridor.bag")

    def uncertain_cells(offset):
        grid, _ = build_grid(scans, track, offset, every=2)
        return int((grid.observed & ~grid.occupied() & ~grid.free()).sum())

    assert uncertain_cells(0.0) < uncertain_cells(0.3) and uncertain_cells(0.0) < uncertain_cells(-0.3)


def test_maps_of_the_two_halves_of_the_corridor_agree_once_scans_are_matched():
    from minitask5.mapping.scan_match import MatchConfig

    scans, track = read_bag("pioneer_hokuyo_corridor.bag")
    odometry = bags.half_agreement(scans, track, offset=0.0)
    matched = bags.half_agreement(scans, track, offset=0.0, match=MatchConfig())
    assert odometry.shared_cells > 10000 and matched.shared_cells > 10000
    # measured 2026-12-13 (docs/benchmarks.md): odometry 0.899 / 0.208, matched 0.952 / 0.449
    assert odometry.agreement > 0.88 and odometry.occupied_iou > 0.18
    assert matched.agreement > 0.94 and matched.occupied_iou > 0.42
