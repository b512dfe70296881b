"""``rosrun minitask5 evaluate``: run whole missions headless over worlds, seeds and policies, and score them.

    rosrun minitask5 evaluate --world comp4034_training --random 10 --random-seed 1 --seeds 3 \\
        --policy default --policy original --policy explore_lite --jobs 2 --out out/evaluation

Writes ``OUT/<world>/<policy>/<seed>/`` (result.json, map.png, the report, the logs) for every
mission, ``OUT/worlds/`` (the generated worlds), and ``OUT/summary.json`` + ``OUT/summary.md``.
"""
from __future__ import annotations

import argparse
import json
import shlex
import sys
import time
from pathlib import Path
from typing import Dict, List, Optional

from minitask5.evaluation.distributed import LOCAL, RayRunner, ray_problem
from minitask5.evaluation.oracle import oracle_time
from minitask5.evaluation.results import succeeded
from minitask5.evaluation.runner import (PROFILES, MissionSpec, MissionsInterrupted, inprocess_problem,
                                         interrupt_on_signals, policy_file, policy_name, run_missions)
from minitask5.evaluation.summary import markdown, summarise
from minitask5.evaluation.worldgen import STYLES, generate_world, style_world_name, write_world
from minitask5.common.files import write_atomic
from minitask5.world import WorldError, open_world, resolve_world_path


def parse_args(argv: Optional[List[str]] = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="evaluate", description=__doc__.splitlines()[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    _world_arguments(parser)
    _mission_arguments(parser)
    parser.add_argument("--out", default="out/evaluation", help="output folder")
    ray_argument(parser)
    parser.add_argument("--resume", action="store_true",
                        help="missions whose folder in --out already holds their result.json are not run again; "
                             "their results are read and summarised with the new ones")
    args = parser.parse_args(argv)
    _check(parser, args)
    return args


def _world_arguments(parser: argparse.ArgumentParser) -> None:
    """Which worlds: named ones and generated ones."""
    parser.add_argument("--world", action="append", default=[], help="world name or path (repeatable)")
    parser.add_argument("--random", type=int, default=0, metavar="N", help="also N generated worlds")
    parser.add_argument("--random-seed", type=int, default=1, metavar="S", help="seed of the first generated world")
    parser.add_argument("--random-style", choices=sorted(STYLES), default="default",
                        help="generated worlds: default, passages (a tile beside a jamb of one or two doors, "
                             "leaving 0.5-0.6 m) or hard (doors 0.5-0.9 m, tiles beside jambs and in the corridor "
                             "leaving 0.45-0.6 m, objects in corners, solvable for the body alone); named STYLE_SEED")


def _mission_arguments(parser: argparse.ArgumentParser) -> None:
    """How each mission runs: seeds, policies, limits, the simulated robot, the engine."""
    parser.add_argument("--seeds", type=int, default=1, metavar="K", help="missions per world and policy (seeds 1..K)")
    parser.add_argument("--policy", action="append", default=[],
                        help="default, original, explore_lite, tuned (config/tuned.yaml) or an explorer parameter YAML "
                        "(repeatable)")
    parser.add_argument("--time-limit", type=float, default=600.0, help="sim seconds per mission")
    parser.add_argument("--speed", type=float, default=0.0, help="real-time factor (0: as fast as the nodes allow)")
    parser.add_argument("--jobs", type=int, default=1, help="missions run in parallel")
    parser.add_argument("--wall-limit", type=float, default=1200.0, help="wall seconds before a mission is ended")
    parser.add_argument("--sim-params", default="", help="simulator parameter file (default config/sim.yaml; "
                        "config/faults/sim_faults.yaml injects sensor and drive faults)")
    parser.add_argument("--navigator-params", default="", help="navigator parameters on top of config/navigator.yaml "
                        "(config/faults/navigator_faults.yaml: aborts, a late start, a crash); the navigator respawns")
    parser.add_argument("--profile", choices=PROFILES, default="gazebo",
                        help="the simulated robot: gazebo (Gazebo's TurtleBot3, a perfect localiser) or tb3_real (a "
                             "real Waffle Pi: LDS-01 zeros and dropouts, compressed camera, odometry drift, no "
                             "localiser; the explorer localises itself from the spawn); results name the policy "
                             "POLICY@tb3_real")
    parser.add_argument("--prebuilt-map", action="store_true",
                        help="run each mission as mission_map.launch: the world's map (rasterised at 0.05 m) served "
                             "on /map, the explorer's grid and the navigator starting from it; results name the "
                             "policy POLICY+map")
    parser.add_argument("--engine", choices=("ros", "inprocess"), default="ros",
                        help="ros: each mission through roscore and the nodes (the reference); inprocess: the "
                             "simulator, the mission and the navigator cores stepped in one process on sim time "
                             "(deterministic, no roscore; --speed 0)")
    parser.add_argument("--until-found", action="store_true",
                        help="in process only: end each mission once every object is found (finished all_found; "
                             "for studies of the time to all objects, which need nothing after it)")


def ray_argument(parser: argparse.ArgumentParser) -> None:
    """``--ray [ADDRESS]`` (evaluate's and tune's)."""
    parser.add_argument("--ray", nargs="?", const=LOCAL, default=None, metavar="ADDRESS",
                        help="run each mission as a Ray task: on a Ray instance started here with --jobs CPUs, or on "
                             "the cluster at ADDRESS (its workers need minitask5); Ray is an optional extra")


def check_ray(parser: argparse.ArgumentParser, args: argparse.Namespace) -> None:
    """With ``--ray``: a parser error saying how to install Ray when it cannot be imported."""
    problem = ray_problem() if args.ray is not None else None
    if problem is not None:
        parser.error(f"--ray: {problem}")


def _check(parser: argparse.ArgumentParser, args: argparse.Namespace) -> None:
    """Defaults that depend on other arguments, and the combinations that make no sense (parser.error)."""
    if not args.world and not args.random:
        args.world = ["comp4034_training"]
    args.policy = args.policy or ["default"]
    for policy in args.policy:
        try:
            policy_file(policy)
        except ValueError as err:
            parser.error(str(err))
    problem = inprocess_problem(args.speed) if args.engine == "inprocess" else None
    if problem is not None:
        parser.error(problem)
    if args.until_found and args.engine != "inprocess":
        parser.error("--until-found needs --engine inprocess (the evaluator ends the mission from the truth)")
    if args.prebuilt_map and args.navigator_params:
        parser.error("--prebuilt-map runs mission_map.launch, which takes no --navigator-params")
    if args.seeds < 1 or args.jobs < 1 or args.random < 0:
        parser.error("--seeds and --jobs must be at least 1, --random at least 0")
    check_ray(parser, args)


def worlds_of(args: argparse.Namespace, out: Path) -> Dict[str, tuple]:
    """name -> (World, file path) for the named and the generated worlds."""
    worlds: Dict[str, tuple] = {}
    for name in args.world:
        world = open_world(name)
        worlds[world.name] = (world, resolve_world_path(name))
    for i in range(args.random):
        seed = args.random_seed + i
        world, data = generate_world(seed, style_world_name(args.random_style, seed), STYLES[args.random_style])
        worlds[world.name] = (world, write_world(data, out / "worlds" / f"{world.name}.yaml"))
    return worlds


class Progress:
    """The progress line: missions done of ``total``, success so far, minutes spent and the ETA (from the pace of
    the missions run since it was made, not of those read back by --resume)."""

    def __init__(self, results: List[dict], total: int):
        self.results, self.total = results, total
        self.first, self.started = len(results), time.monotonic()
        self.show()

    def show(self) -> None:
        done, width = len(self.results), 30
        filled = int(width * done / self.total)
        rate = sum(map(succeeded, self.results)) / done if done else 0.0
        elapsed = time.monotonic() - self.started
        ran = done - self.first
        eta = f", ETA {elapsed / ran * (self.total - done) / 60:.1f} min" if ran and done < self.total else ""
        print(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{self.total} missions, success {100 * rate:.0f} %, "
              f"{elapsed / 60:.1f} min{eta}", end="" if done < self.total else "\n", file=sys.stderr, flush=True)


def earlier_result(spec: MissionSpec) -> Optional[dict]:
    """The result.json already in the mission's folder, if it is this mission's (world, policy, seed, engine)."""
    path = spec.folder / "result.json"
    try:
        result = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    same = (result.get("world"), result.get("policy"), result.get("seed"), result.get("engine", "ros")) == \
        (spec.world.name, spec.name, spec.seed, spec.engine)
    return result if same else None


def main(argv: Optional[List[str]] = None) -> int:
    args = parse_args(argv)
    interrupt_on_signals()
    out = Path(args.out).resolve()
    try:
        worlds = worlds_of(args, out)
    except (WorldError, RuntimeError) as err:
        print(f"evaluate: {err}", file=sys.stderr)
        return 2
    oracles = {name: oracle_time(world) for name, (world, _) in worlds.items()}
    specs = mission_specs(args, worlds, out)
    results: List[dict] = [r for r in map(earlier_result, specs) if r is not None] if args.resume else []
    if results:
        print(f"evaluate: {len(results)} missions already in {out}: not run again", file=sys.stderr)
    done = {(r["world"], r["policy"], r["seed"]) for r in results}
    to_run = [s for s in specs if (s.world.name, s.name, s.seed) not in done]
    if args.ray is not None:
        _run_on_ray(to_run, oracles, results, len(specs), args.ray, args.jobs)
    else:
        _run_all(to_run, oracles, results, len(specs), args.jobs)
    if not results:
        return 130
    _write_summary(results, specs, argv, out)
    print(f"evaluate: {len(results)} missions; results in {out}")
    return 0


def mission_specs(args: argparse.Namespace, worlds: Dict[str, tuple], out: Path) -> List[MissionSpec]:
    """Every mission to run: world x policy x seed, each in its folder under ``out``."""
    sim_params = Path(args.sim_params) if args.sim_params else None
    navigator_params = Path(args.navigator_params) if args.navigator_params else None
    return [MissionSpec(world, path, policy, seed,
                        out / name / policy_name(policy, args.profile, args.prebuilt_map) / str(seed),
                        args.time_limit, args.speed, args.wall_limit, sim_params, navigator_params, args.profile,
                        args.prebuilt_map, args.engine, args.until_found)
            for name, (world, path) in worlds.items() for policy in args.policy
            for seed in range(1, args.seeds + 1)]


def _run_all(to_run: List[MissionSpec], oracles: Dict[str, float], results: List[dict], total: int,
             jobs: int) -> None:
    """Run ``to_run`` ``jobs`` at a time, appending each result to ``results`` as it comes (a progress line of
    ``total``); Ctrl-C or SIGTERM ends the running missions and keeps what finished."""
    progress = Progress(results, total)

    def taken(result: dict) -> None:
        results.append(result)
        progress.show()

    try:
        run_missions(to_run, oracles, jobs, on_result=taken)
    except MissionsInterrupted as interrupted:
        print(f"\nevaluate: interrupted; ended {interrupted.ended} running missions", file=sys.stderr)


def _run_on_ray(to_run: List[MissionSpec], oracles: Dict[str, float], results: List[dict], total: int,
                address: str, jobs: int) -> None:
    """As :func:`_run_all`, each mission a Ray task (evaluation/distributed.py) on the instance at ``address``."""
    runner = RayRunner(address, jobs)
    print(f"evaluate: Ray at {address} with {runner.workers()} CPUs", file=sys.stderr)
    progress = Progress(results, total)

    def taken(result: dict) -> None:
        results.append(result)
        progress.show()

    try:
        runner.run(to_run, oracles, on_result=taken)
    except KeyboardInterrupt:
        print(f"\nevaluate: interrupted; cancelled the Ray tasks left ({total - len(results)} missions)",
              file=sys.stderr)
    finally:
        runner.shutdown()


def _write_summary(results: List[dict], specs: List[MissionSpec], argv: Optional[List[str]], out: Path) -> None:
    """Sort ``results`` as ``specs`` are and write summary.json and summary.md into ``out`` (and print it)."""
    order = {(s.world.name, s.name, s.seed): i for i, s in enumerate(specs)}
    results.sort(key=lambda r: order[(r["world"], r["policy"], r["seed"])])
    summary = summarise(results)
    summary["command"] = "rosrun minitask5 evaluate " + " ".join(shlex.quote(a) for a in (argv or sys.argv[1:]))
    summary["missions"] = results
    write_atomic(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    write_atomic(out / "summary.md", markdown(summary, summary["command"]) + "\n")
    print(markdown(summary, summary["command"]))
