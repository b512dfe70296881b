#!/usr/bin/python3
"""Build the occupancy grid from a recorded laser bag and save it as a PNG (for docs/).

    tools/bag_map.py BAG OUT.png [--offset S] [--scan /scan] [--pose /pose]

Scans are paired with the odometry pose interpolated at (scan stamp + offset); the laser is
taken to sit at the base frame (the Pioneer bags record no base -> laser transform).
"""
import argparse
import sys
from pathlib import Path

import cv2
import numpy as np
import rosbag

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from minitask5.mapping.occupancy import GridConfig, OccupancyGrid  # noqa: E402
from minitask5.mapping.trajectory import PoseTrack  # noqa: E402
from minitask5.scan import classify_scan  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("bag")
    parser.add_argument("out")
    parser.add_argument("--offset", type=float, default=0.0, help="s added to scan stamps (default 0)")
    parser.add_argument("--scan", default="/scan")
    parser.add_argument("--pose", default="/pose")
    args = parser.parse_args()
    scans, times, poses = [], [], []
    with rosbag.Bag(args.bag) as bag:
        for topic, msg, _ in bag.read_messages(topics=[args.scan, args.pose]):
            if topic == args.scan:
                scans.append(msg)
            else:
                q = msg.pose.pose.orientation
                times.append(msg.header.stamp.to_sec())
                poses.append((msg.pose.pose.position.x, msg.pose.pose.position.y,
                              np.arctan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))))
    track = PoseTrack.from_samples(times, poses)
    grid = OccupancyGrid(GridConfig(initial_extent=(-2, -2, 2, 2), max_free_range=5.0))
    for scan in scans:
        pose = track.at(scan.header.stamp.to_sec() + args.offset)
        if pose is not None:
            grid.update(pose, classify_scan(scan.ranges, scan.angle_min, scan.angle_increment, scan.range_min,
                                            scan.range_max))
    data = grid.to_int8().astype(int)
    image = np.where(data < 0, 160, 255 - data * 255 // 100).astype(np.uint8)
    image = cv2.cvtColor(np.flipud(image), cv2.COLOR_GRAY2BGR)
    xy = np.array([track.at(t)[:2] for t in track.times])
    pixels = np.stack([(xy[:, 0] - grid.geometry.origin_x) / grid.geometry.resolution,
                       grid.geometry.height - (xy[:, 1] - grid.geometry.origin_y) / grid.geometry.resolution], axis=1)
    cv2.polylines(image, [np.round(pixels).astype(np.int32)], False, (40, 40, 220), 1)
    image = cv2.resize(image, None, fx=2, fy=2, interpolation=cv2.INTER_NEAREST)
    cv2.imwrite(args.out, image)
    print(f"{args.out}: {len(scans)} scans, {grid.geometry.width}x{grid.geometry.height} cells, "
          f"{int(grid.occupied().sum())} occupied, {int(grid.free().sum())} free")
    return 0


if __name__ == "__main__":
    sys.exit(main())
