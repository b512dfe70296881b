"""``rosrun minitask5 benchmark WHAT``: print benchmark figures (no ROS master needed)."""
from __future__ import annotations

import argparse
import os
import platform
from typing import List, Optional

from minitask5.common.files import package_path
from minitask5.world import open_world


def _pin_to_one_core() -> str:
    import cv2

    cv2.setNumThreads(1)  # OpenCV's thread pool on one pinned core only thrashes
    try:
        core = min(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {core})
        return f"pinned to core {core}"
    except (AttributeError, OSError):
        return "not pinned"


def bench_sim(world_name: str, seconds: float) -> None:
    from minitask5.bench.sim_bench import laser_speedup, real_time_factor

    world = open_world(world_name)
    print(f"# sim benchmark: world {world.name}, {seconds:.0f} s of sim time per case, physics 100 Hz, "
          f"laser 5 Hz, camera 10 Hz; {_pin_to_one_core()}; {platform.processor() or platform.machine()}")
    print("| camera | real-time factor | camera ms/frame | laser ms/scan | physics us/step | driven, collisions |")
    print("|---|---|---|---|---|---|")
    for width, height in ((640, 480), (320, 240)):
        r = real_time_factor(world, width, height, seconds)
        print(f"| {width}x{height} | {r['real_time_factor']:.1f}x | {r['camera_ms']:.1f} | {r['laser_ms']:.2f} "
              f"| {r['physics_us']:.0f} | {r['path_m']:.1f} m, {r['collisions']} |")
    laser = laser_speedup(world)
    print(f"\nlaser scan: vectorised {laser['vectorised_ms']:.2f} ms, naive per-beam Python "
          f"{laser['naive_ms']:.1f} ms (baseline): {laser['speedup']:.0f}x faster, "
          f"same ranges: {'yes' if laser['agree'] else 'NO'}")


def bench_nav() -> None:
    from minitask5.bench.nav_bench import cases, plan_timing

    print(f"# planner benchmark: 0.05 m cells, 8-connected Dijkstra (scipy); {_pin_to_one_core()}")
    print("| case | cells | path | first plan (builds the graph) | plan, median of 5 | "
          "baseline: pure-Python A* | speed-up | cost vs baseline |")
    print("|---|---|---|---|---|---|---|---|")
    for name, costmap, start, goal in cases():
        r = plan_timing(costmap, start, goal)
        print(f"| {name} | {r['cells']} | {r['length_m']:.1f} m | {r['first_ms']:.0f} ms | {r['median_ms']:.0f} ms "
              f"| {r['baseline_ms']:.0f} ms | {r['baseline_ms'] / r['median_ms']:.0f}x | {r['cost_ratio']:.3f} |")


def bench_core() -> None:
    from minitask5.bench.core_bench import blob_detection, frontier_extraction, grid_update

    print(f"# core benchmark; {_pin_to_one_core()}")
    g = grid_update()
    print(f"grid update, one {g['beams']}-beam scan at 0.05 m: {g['ours_ms']:.2f} ms median; the coursework's per-beam "
          f"get_line update (baseline): {g['baseline_ms']:.1f} ms; {g['ratio']:.0f}x faster "
          "(median of interleaved rounds)")
    f = frontier_extraction()
    print(f"frontier extraction: 400x400 {f['ours_400_ms']:.1f} ms, 2000x2000 {f['ours_2000_ms']:.0f} ms; "
          f"pure-Python neighbour scan of 400x400 (baseline, cells only): {f['baseline_400_ms']:.0f} ms; "
          f"{f['baseline_400_ms'] / f['ours_400_ms']:.0f}x faster")
    b = blob_detection()
    print(f"blob detection, 640x480, {b['blobs']} blobs: {b['ours_ms']:.2f} ms median; one centroid per mask "
          f"(coursework, baseline): {b['baseline_ms']:.2f} ms; ratio {b['ours_ms'] / b['baseline_ms']:.1f}")


def bench_bags(offsets=(0.0, 0.06, 0.12, 0.18, 0.24)) -> None:
    """Half-vs-half map agreement on the real corridor bag, odometry against scan matching."""
    from minitask5.mapping.scan_match import MatchConfig
    from minitask5.ros.bags import half_agreement, read_scans_and_poses

    bag = package_path("test", "data", "bags", "pioneer_hokuyo_corridor.bag")
    scans, track = read_scans_and_poses(str(bag))
    print("| offset (s) | poses | shared cells | agreement | occupied IoU |")
    print("|---|---|---|---|---|")
    for offset in offsets:
        for name, match in (("odometry", None), ("scan-matched", MatchConfig())):
            a = half_agreement(scans, track, offset, match)
            print(f"| {offset:.2f} | {name} | {a.shared_cells} | {a.agreement:.3f} | {a.occupied_iou:.3f} |")


def bench_engines(worlds: List[str], seeds: int, jobs: int, time_limit: float, out: str) -> int:
    """The same missions through ROS and in process: mission by mission, and the ratio of the means."""
    from pathlib import Path

    from minitask5.bench.engines_bench import compare, run_both

    folder = Path(out)
    ros, inprocess = run_both(worlds, seeds, jobs, time_limit, folder)
    lines, ratio, differ = compare(ros, inprocess)
    print(f"# engines benchmark: {len(lines) - 2} missions, --jobs {jobs}, results in {folder}")
    print("\n".join(lines))
    print("\nmean time to all objects, ROS / in process: " + ("-" if ratio is None else f"{ratio:.2f}")
          + f"; missions whose finds or success differ: {differ}")
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="benchmark", description="Print benchmark figures.")
    sub = parser.add_subparsers(dest="what", required=True)
    sim = sub.add_parser("sim", help="simulator real-time factor at 640x480 and 320x240")
    sim.add_argument("--world", default="comp4034_training")
    sim.add_argument("--seconds", type=float, default=20.0, help="sim seconds per case (default 20)")
    mission = sub.add_parser("mission", help="one in-process mission's wall time, part by part")
    mission.add_argument("--world", default="comp4034_training")
    mission.add_argument("--seconds", type=float, default=240.0, help="sim seconds (default 240)")
    mission.add_argument("--seed", type=int, default=2)
    sub.add_parser("nav", help="planning time for long paths against a pure-Python A* baseline")
    sub.add_parser("core", help="grid update, frontier extraction and blob detection against baselines")
    sub.add_parser("bags", help="half-vs-half map agreement on the real corridor bag, for several time offsets")
    sub.add_parser("localise", help="the explorer's own localiser on real-TurtleBot3 sensors: ms per scan, error")
    engines = sub.add_parser("engines", help="the same missions through ROS and in process (needs ROS)")
    engines.add_argument("--world", action="append", default=[], help="world name or path (repeatable; default: "
                         "the three scenario worlds of test/data/worlds)")
    engines.add_argument("--seeds", type=int, default=2)
    engines.add_argument("--jobs", type=int, default=1)
    engines.add_argument("--time-limit", type=float, default=200.0, help="sim seconds per mission")
    engines.add_argument("--out", default="out/engines", help="output folder (two evaluate folders)")
    engines.add_argument("--compare", nargs=2, metavar=("ROS_OUT", "INPROCESS_OUT"),
                         help="run nothing: compare two evaluate folders of the same table, policy by policy")
    args = parser.parse_args(argv)
    if args.what == "sim":
        bench_sim(args.world, args.seconds)
    elif args.what == "mission":
        from minitask5.bench.mission_bench import bench_mission

        bench_mission(args.world, args.seconds, args.seed)
    elif args.what == "nav":
        bench_nav()
    elif args.what == "core":
        bench_core()
    elif args.what == "bags":
        bench_bags()
    elif args.what == "engines" and args.compare:
        from pathlib import Path

        from minitask5.bench.engines_bench import compare_tables

        print("\n".join(compare_tables(Path(args.compare[0]), Path(args.compare[1]))))
    elif args.what == "engines":
        scenarios = [str(package_path("test", "data", "worlds", f"scenario_{name}.yaml"))
                     for name in ("pocket", "retry", "slit")]
        return bench_engines(args.world or scenarios, args.seeds, args.jobs, args.time_limit, args.out)
    elif args.what == "localise":
        from minitask5.bench.localise_bench import bench_localise

        bench_localise()
    return 0
