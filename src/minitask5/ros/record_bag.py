"""``record_sim_bag``: record a short mission of the embedded simulator into a bag, for replay tests.

Runs mission.launch (sim + navigator + explorer) on a master of its own, at real time, with the
camera rendering small frames (downscaled: a bag of a few MB), and records what a robot's
drivers would publish: /scan, /odom, /tf, /tf_static, the camera's image and camera_info (replay
with ``rosbag play --clock``). Nothing the explorer computed is recorded, so a replay rebuilds it
from the sensors.
"""
from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import List, Optional

import yaml

from minitask5.evaluation.runner import MissionSpec, end_launch, free_port, launch_command
from minitask5.common.files import package_path
from minitask5.world import WorldError, open_world, resolve_world_path

SENSOR_TOPICS = ("/scan", "/odom", "/tf", "/tf_static", "/camera/rgb/image_raw", "/camera/rgb/camera_info")


def parse_args(argv: Optional[List[str]]) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="record_sim_bag", description=__doc__.splitlines()[0])
    parser.add_argument("out", help="bag file to write (e.g. test/data/bags/sim_training.bag)")
    parser.add_argument("--world", default="comp4034_training", help="world name or path")
    parser.add_argument("--seconds", type=float, default=90.0, help="sim seconds of mission to record")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--camera", default="160x120", help="image size WxH (default 160x120)")
    parser.add_argument("--camera-rate", type=float, default=5.0, help="images per second (default 5)")
    args = parser.parse_args(argv)
    try:
        args.width, args.height = (int(v) for v in args.camera.lower().split("x"))
    except ValueError:
        parser.error(f"--camera must be WxH, e.g. 160x120, got {args.camera!r}")
    return args


def sim_params_for(args: argparse.Namespace, folder: Path) -> Path:
    """config/sim.yaml with the recording's camera size and rate."""
    values = yaml.safe_load(package_path("config", "sim.yaml").read_text())
    values.update(camera_width=args.width, camera_height=args.height, camera_rate=args.camera_rate)
    path = folder / "sim_record.yaml"
    path.write_text(yaml.safe_dump(values))
    return path


def main(argv: Optional[List[str]] = None) -> int:
    args = parse_args(argv)
    out = Path(args.out).resolve()
    out.parent.mkdir(parents=True, exist_ok=True)
    folder = Path(tempfile.mkdtemp(prefix="record_sim_bag_"))  # the mission's log, report and parameters
    try:
        world = open_world(args.world)
    except WorldError as err:
        print(f"record_sim_bag: {err}", file=sys.stderr)
        return 2
    spec = MissionSpec(world, resolve_world_path(args.world), "default", args.seed, folder, time_limit=args.seconds,
                       speed=1.0, sim_params=sim_params_for(args, folder))
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_LOG_DIR=str(folder / "log"))
    with open(folder / "mission.log", "wb") as log:
        mission = subprocess.Popen(launch_command(spec, port), stdout=log, stderr=subprocess.STDOUT, env=env,
                                   start_new_session=True)
        time.sleep(3.0)  # the master is up; the sim waits for the nodes' first heartbeats
        recorder = subprocess.Popen(["rosbag", "record", "--lz4", "-O", str(out), *SENSOR_TOPICS], stdout=log,
                                    stderr=subprocess.STDOUT, env=env, start_new_session=True)
        try:
            mission.wait(timeout=args.seconds * 3 + 120)
        except subprocess.TimeoutExpired:
            print("record_sim_bag: the mission did not end in time; stopping", file=sys.stderr)
        finally:
            os.killpg(recorder.pid, signal.SIGINT)
            recorder.wait(30)
            end_launch(mission, port)
    if not out.exists():
        print(f"record_sim_bag: no bag written; see {folder / 'mission.log'}", file=sys.stderr)
        return 1
    found = [line.split("explorer: ", 1)[1] for line in (folder / "mission.log").read_text(errors="replace")
             .splitlines() if "explorer: Found" in line]
    print(f"record_sim_bag: {out} ({out.stat().st_size / 1e6:.1f} MB); the mission: {'; '.join(found) or 'no finds'}"
          f" (log in {folder})")
    return 0
