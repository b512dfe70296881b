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

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from minitask5.ros.bags import grid_from_scans, read_scans_and_poses  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("bag")
    parser.add_argument("out")
    parser.add_argument("--offset", type=float, default=0.0, help="s added to scan stamps (default 0)")
    parser.add_argument("--scan", default="/scan")
    parser.add_argument("--pose", default="/pose")
    args = parser.parse_args()
    scans, track = read_scans_and_poses(args.bag, args.scan, args.pose)
    grid, _ = grid_from_scans(scans, track, args.offset)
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
