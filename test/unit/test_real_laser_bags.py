"""The occupancy grid ingests real Hokuyo scans recorded on a Pioneer (shared/realdata/bags).

726 beams over 255 degrees, range_min 0.02 m, about 7 % of readings below range_min and
11-23 % inf/NaN; poses on /pose (odom -> base_link, the laser at base_link), with scan stamps
lagging the odometry by about 0.12 s. Reading a bag needs no roscore.
"""
from pathlib import Path

import numpy as np
import pytest

from minitask5.mapping.occupancy import GridConfig, OccupancyGrid
from minitask5.mapping.trajectory import PoseTrack

BAGS = Path(__file__).resolve().parents[1] / "data" / "bags"
rosbag = pytest.importorskip("rosbag")


def read_bag(name):
    scans, times, poses = [], [], []
    with rosbag.Bag(str(BAGS / name)) as bag:
        for topic, msg, _ in bag.read_messages(topics=["/scan", "/pose"]):
            if topic == "/scan":
                scans.append(msg)
            else:
                q = msg.pose.pose.orientation
                times.append(msg.header.stamp.to_sec())
                poses.append((msg.pose.pose.position.x, msg.pose.pose.position.y,
                              np.arctan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))))
    return scans, PoseTrack.from_samples(times, poses)


def build_grid(scans, track, offset, every=1):
    from minitask5.scan import classify_scan

    grid = OccupancyGrid(GridConfig(resolution=0.05, initial_extent=(-2, -2, 2, 2), max_free_range=5.0))
    used = 0
    for scan in scans[::every]:
        pose = track.at(scan.header.stamp.to_sec() + offset)
        if pose is None:
            continue
        grid.update(pose, classify_scan(scan.ranges, scan.angle_min, scan.angle_increment, scan.range_min,
                                        scan.range_max))
        used += 1
    return grid, used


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
