"""Command-line entry points that need no ROS master."""
from __future__ import annotations

import argparse
import json
import sys
from typing import List, Optional

from minitask5.maps import FREE, OCCUPIED, rasterize_world, save_map
from minitask5.world import WorldError, describe, open_world


def world_to_map(argv: Optional[List[str]] = None) -> int:
    """``world_to_map WORLD OUT_DIR [--resolution R]``: write a map_server map of a world."""
    parser = argparse.ArgumentParser(
        prog="world_to_map",
        description="Rasterise a world file into a map_server map (PGM + YAML) of what the laser sees.")
    parser.add_argument("world", help="world name (e.g. comp4034_training) or path to a world YAML")
    parser.add_argument("out_dir", help="folder to write WORLD.pgm and WORLD.yaml into")
    parser.add_argument("--resolution", type=float, default=0.05, help="cell size in m (default 0.05)")
    parser.add_argument("--name", help="base name of the files (default: the world's name)")
    args = parser.parse_args(argv)
    if args.resolution <= 0:
        parser.error(f"--resolution must be positive, got {args.resolution}")
    try:
        world = open_world(args.world)
    except WorldError as err:
        print(f"world_to_map: {err}", file=sys.stderr)
        return 2
    grid = rasterize_world(world, args.resolution)
    yaml_path = save_map(grid, args.out_dir, args.name or world.name)
    free_m2 = float((grid.data == FREE).sum()) * grid.resolution ** 2
    summary = dict(describe(world))
    summary.update({"map": str(yaml_path), "cells": [grid.width, grid.height],
                    "free_area_m2": round(free_m2, 2),
                    "occupied_cells": int((grid.data == OCCUPIED).sum())})
    print(json.dumps(summary))
    return 0


def sim_snapshot(argv: Optional[List[str]] = None) -> int:
    """``sim_snapshot WORLD X Y YAW OUT.png``: the simulated camera's image from a robot pose."""
    import cv2

    from minitask5.sim.camera import CameraConfig
    from minitask5.sim.simulator import SimConfig, Simulator

    parser = argparse.ArgumentParser(
        prog="sim_snapshot",
        description="Write the simulated camera image seen by a waffle whose base_footprint is at X Y YAW.")
    parser.add_argument("world", help="world name or path")
    parser.add_argument("x", type=float, help="base_footprint x in map (m)")
    parser.add_argument("y", type=float, help="base_footprint y in map (m)")
    parser.add_argument("yaw", type=float, help="heading in map (rad)")
    parser.add_argument("out", help="PNG file to write")
    parser.add_argument("--width", type=int, default=640, help="image width in px (default 640)")
    parser.add_argument("--height", type=int, default=480, help="image height in px (default 480)")
    args = parser.parse_args(argv)
    try:
        world = open_world(args.world)
    except WorldError as err:
        print(f"sim_snapshot: {err}", file=sys.stderr)
        return 2
    sim = Simulator(world, SimConfig(camera=CameraConfig(width=args.width, height=args.height)))
    sim.body.x, sim.body.y, sim.body.yaw = args.x, args.y, args.yaw
    if not cv2.imwrite(args.out, sim.image()[:, :, ::-1]):
        print(f"sim_snapshot: cannot write {args.out}", file=sys.stderr)
        return 1
    print(f"sim_snapshot: {args.out} from ({args.x}, {args.y}, {args.yaw}) in {world.name}")
    return 0
