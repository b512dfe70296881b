#!/usr/bin/python3
"""Run whole missions in the simulator for several seeds and print a results table.

    tools/run_missions.py [--seeds 1 2 3] [--world comp4034_training] [--sim-params FILE]
                          [--time-limit 400] [--explorer-overrides FILE] [--out out/missions]

Each mission runs mission.launch on a roscore of its own (a free port), sequentially, and is
ended by PID if it overruns. A precursor of ``rosrun minitask5 evaluate`` (issue 7).
"""
import argparse
import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from minitask5.evaluation.scoring import score_objects  # noqa: E402
from minitask5.world import open_world  # noqa: E402


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def run(seed: int, args, out: Path) -> dict:
    folder = out / f"seed_{seed}"
    folder.mkdir(parents=True, exist_ok=True)
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}")
    command = ["roslaunch", "-p", str(port), "minitask5", "mission.launch", f"seed:={seed}", f"world:={args.world}",
               f"time_limit:={args.time_limit}", f"report_path:={folder / 'report.json'}",
               f"stats_path:={folder / 'stats.json'}"]
    if args.sim_params:
        command.append(f"sim_params:={Path(args.sim_params).resolve()}")
    if args.explorer_overrides:
        command.append(f"explorer_overrides:={Path(args.explorer_overrides).resolve()}")
    started = time.monotonic()
    with open(folder / "mission.log", "wb") as log:
        proc = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True)
        try:
            proc.wait(timeout=args.wall_limit)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGINT)
            try:
                proc.wait(30)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
    wall = time.monotonic() - started
    report = json.loads((folder / "report.json").read_text())
    stats = json.loads((folder / "stats.json").read_text())
    score = score_objects(open_world(args.world), report["objects"])
    last_find = max((o["found_at_s"] for o in report["objects"]), default=None)
    return {"seed": seed, "finished": report["finished"], "sim_s": report["elapsed_s"], "wall_s": round(wall),
            "found": f"{score.objects_found}/{score.objects_total}", "false": score.false_positives,
            "max_error_m": round(score.max_error, 2), "all_found_at_s": last_find if score.all_found else None,
            "collisions": stats["collisions"], "tile_entries": stats["tile_entries"],
            "path_m": report["path_length_m"], "coverage": report["camera_coverage"]}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    parser.add_argument("--world", default="comp4034_training")
    parser.add_argument("--sim-params", default="")
    parser.add_argument("--explorer-overrides", default="", help="e.g. config/original_design.yaml")
    parser.add_argument("--time-limit", type=float, default=400.0)
    parser.add_argument("--wall-limit", type=float, default=900.0, help="wall seconds before a mission is ended")
    parser.add_argument("--out", default=str(REPO / "out" / "missions"))
    args = parser.parse_args()
    out = Path(args.out).resolve()  # nodes run in $ROS_HOME: relative paths would land there
    rows = []
    keys = ["seed", "finished", "sim_s", "all_found_at_s", "found", "false", "max_error_m", "collisions",
            "tile_entries", "path_m", "coverage", "wall_s"]
    print("| " + " | ".join(keys) + " |")
    print("|" + "---|" * len(keys))
    for seed in args.seeds:
        row = run(seed, args, out)
        rows.append(row)
        print("| " + " | ".join(str(row[k]) for k in keys) + " |", flush=True)
    (out / "summary.json").write_text(json.dumps(rows, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
