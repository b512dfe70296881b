"""Run one whole mission headless (simulator + navigator + explorer via mission.launch, or in one process with
``engine`` inprocess) and score it.

Each mission gets its own roscore on a free port, its own log folder, a wall-time bound, and is
ended by PID: roslaunch's process group first (SIGINT, as Ctrl-C), then every process left that
talks to that master. An in-process mission is a child forked from a server that has the engine
imported (forked.py), ended by its process group likewise. Nothing here imports rospy.
"""
from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Set

import cv2

from minitask5.evaluation.forked import KEEP_FREED, ForkedMission
from minitask5.evaluation.picture import mission_picture
from minitask5.evaluation.results import mission_result
from minitask5.common.files import package_path, write_atomic
from minitask5.maps import MapFileError, load_map, rasterize_world, save_map
from minitask5.world import World

CONFIG_DIR = package_path("config")
POLICY_FILES = {"default": None, "original": CONFIG_DIR / "original_design.yaml",
                "explore_lite": CONFIG_DIR / "explore_lite.yaml", "tuned": CONFIG_DIR / "tuned.yaml"}
PREBUILT_MAP_POLICIES = ("original",)  # its move_base planned on a prebuilt map: the navigator gets the world's
# glibc hands large freed blocks (images, grids: a mission's nodes make such arrays every cycle) back to the kernel,
# and the next one of that size is faulted in again page by page: about a tenth of an in-process mission's time.
# A mission's processes keep them instead (the same results; a little more memory held).
ALLOCATOR_ENV = {"MALLOC_MMAP_THRESHOLD_": str(KEEP_FREED), "MALLOC_TRIM_THRESHOLD_": str(KEEP_FREED)}
_running: Dict[int, Any] = {}  # port -> roslaunch (Popen) or a ForkedMission, for ending everything on Ctrl-C
_ended: Set[int] = set()  # ports of missions end_all_running ended under way: no results
_running_lock = threading.Lock()
_ports_given: Set[int] = set()  # masters' ports handed out by free_port
_ports_lock = threading.Lock()


def policy_file(policy: str) -> Optional[Path]:
    """The explorer overrides of a named policy, or the policy itself when it is a YAML path."""
    if policy in POLICY_FILES:
        return POLICY_FILES[policy]
    path = Path(policy)
    if not path.is_file():
        raise ValueError(f"--policy {policy}: not one of {', '.join(POLICY_FILES)} and not a file")
    return path.resolve()


PROFILES = ("gazebo", "tb3_real")  # mission.launch's robot profiles (config/sim.yaml, config/sim_tb3_real.yaml)


def policy_name(policy: str, profile: str = "gazebo", prebuilt_map: bool = False) -> str:
    """A policy's name in results, with the robot profile when it is not Gazebo's (``default@tb3_real``)
    and ``+map`` when the explorer starts from a prebuilt map (``default+map``)."""
    name = policy if policy in POLICY_FILES else Path(policy).stem
    name += "+map" if prebuilt_map else ""
    return name if profile == "gazebo" else f"{name}@{profile}"


@dataclass(frozen=True)
class MissionSpec:
    """What to run: a world file, a policy, a seed, limits (sim s, wall s), speed and where to write."""

    world: World
    world_path: Path
    policy: str
    seed: int
    folder: Path
    time_limit: float = 600.0
    speed: float = 0.0
    wall_limit: float = 1200.0
    sim_params: Optional[Path] = None
    navigator_params: Optional[Path] = None  # on top of config/navigator.yaml (faults); the navigator respawns
    profile: str = "gazebo"  # or tb3_real: a real Waffle Pi's sensors, no localiser (the explorer localises itself)
    prebuilt_map: bool = False  # mission_map.launch: the world's map served on /map, the explorer starts from it
    engine: str = "ros"  # or inprocess: simulator, mission and navigator cores in one process (evaluation/inprocess.py)
    until_found: bool = False  # inprocess only: ended once every object is found (finished all_found)

    @property
    def name(self) -> str:
        """The policy as results name it."""
        return policy_name(self.policy, self.profile, self.prebuilt_map)


def free_port() -> int:
    """A free TCP port on 127.0.0.1 for a mission's master, never one this process handed out before: the
    kernel gave two missions starting at once the same port (the second roslaunch failed: "port ... is already
    in use", "run_id on parameter server does not match")."""
    with _ports_lock:
        while True:
            with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
                sock.bind(("127.0.0.1", 0))
                port = int(sock.getsockname()[1])
            if port not in _ports_given:
                _ports_given.add(port)
                return port


def launch_command(spec: MissionSpec, port: int) -> List[str]:
    folder = spec.folder.resolve()  # nodes run in $ROS_HOME: relative paths would land there
    launch = "mission_map.launch" if spec.prebuilt_map else "mission.launch"
    command = ["roslaunch", "-p", str(port), "minitask5", launch, f"world:={spec.world_path.resolve()}",
               f"seed:={spec.seed}", f"speed:={spec.speed}", f"time_limit:={spec.time_limit}",
               f"report_path:={folder / 'report.json'}", f"stats_path:={folder / 'stats.json'}"]
    overrides = policy_file(spec.policy)
    if overrides is not None:
        command.append(f"explorer_overrides:={overrides}")
    if spec.prebuilt_map:  # the map a user would have made of the world (map_server files)
        command.append(f"map:={save_map(rasterize_world(spec.world, 0.05), folder, 'prebuilt_map')}")
    elif spec.policy in PREBUILT_MAP_POLICIES:
        command.append(f"navigator_map:={save_map(rasterize_world(spec.world, 0.05), folder, 'navigator_map')}")
    if spec.profile != "gazebo":  # the explorer starts where the robot spawns, as a user gives amcl its start
        spawn = spec.world.robot_pose
        command += [f"profile:={spec.profile}", f"initial_pose_x:={spawn.x}", f"initial_pose_y:={spawn.y}",
                    f"initial_pose_a:={spawn.yaw}"]
    if spec.sim_params is not None:
        command.append(f"sim_params:={spec.sim_params.resolve()}")
    if spec.navigator_params is not None:
        command += [f"navigator_overrides:={spec.navigator_params.resolve()}", "navigator_respawn:=true"]
    return command


def inprocess_problem(speed: float) -> Optional[str]:
    """Why the in-process engine cannot run such a mission, or None: it stands for mission.launch and
    mission_map.launch (either profile), as fast as they go."""
    if speed != 0.0:
        return "--engine inprocess runs missions as fast as they go: --speed 0"
    return None


def inprocess_command(spec: MissionSpec) -> List[str]:
    """The in-process engine's command for ``spec``: mission.launch with its profile, in one process."""
    problem = inprocess_problem(spec.speed)
    if problem is not None:
        raise ValueError(problem)
    folder = spec.folder.resolve()
    command = [sys.executable, "-m", "minitask5.evaluation.inprocess", "--world", str(spec.world_path.resolve()),
               "--folder", str(folder), "--seed", str(spec.seed), "--time-limit", str(spec.time_limit),
               "--profile", spec.profile]
    overrides = policy_file(spec.policy)
    if overrides is not None:
        command += ["--policy-file", str(overrides)]
    if spec.prebuilt_map:
        command.append("--prebuilt-map")
    elif spec.policy in PREBUILT_MAP_POLICIES:
        command.append("--navigator-map")
    if spec.until_found:
        command.append("--until-found")
    if spec.sim_params is not None:
        command += ["--sim-params", str(spec.sim_params.resolve())]
    if spec.navigator_params is not None:
        command += ["--navigator-params", str(spec.navigator_params.resolve())]
    return command


def _processes_of_master(port: int) -> List[int]:
    """PIDs of this user's processes whose environment points at the master on ``port``."""
    marker = f"ROS_MASTER_URI=http://127.0.0.1:{port}".encode()
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit() or int(entry.name) == os.getpid():
            continue
        try:
            if marker in (entry / "environ").read_bytes().split(b"\0"):
                found.append(int(entry.name))
        except OSError:
            continue
    return found


def end_launch(proc: Any, port: int) -> None:
    """End a roslaunch started on its own master at ``port`` (SIGINT, then SIGKILL) and whatever it left, or a
    :class:`ForkedMission` likewise."""
    if proc.poll() is None:
        _signal_group(proc.pid, signal.SIGINT)
        try:
            proc.wait(30)
        except subprocess.TimeoutExpired:
            _signal_group(proc.pid, signal.SIGKILL)
            proc.wait(10)
    for pid in _processes_of_master(port):  # anything roslaunch left behind
        try:
            os.kill(pid, signal.SIGKILL)
        except OSError:
            pass


def _signal_group(pid: int, signum: int) -> None:
    """Send ``signum`` to the process group that ``pid`` leads, or to ``pid`` alone if it leads none yet (a forked
    mission in its first instants)."""
    try:
        os.killpg(pid, signum)
    except ProcessLookupError:
        try:
            os.kill(pid, signum)
        except ProcessLookupError:
            pass


def end_all_running() -> int:
    """End every mission still running (Ctrl-C on the evaluator); returns how many there were. Each comes back
    from :func:`run_mission` marked ``interrupted``, with no result.json, so that ``--resume`` runs it again."""
    with _running_lock:
        running = list(_running.items())
        _ended.update(port for port, _ in running)
    for port, proc in running:
        end_launch(proc, port)
    return len(running)


class MissionsInterrupted(KeyboardInterrupt):
    """Ctrl-C (or SIGTERM, see :func:`interrupt_on_signals`) during :func:`run_missions`: ``ended`` missions were
    running and are ended; those that had finished were handed over first."""

    def __init__(self, ended: int):
        super().__init__(ended)
        self.ended = ended


def run_missions(specs: List[MissionSpec], oracles: Dict[str, float], jobs: int,
                 on_result: Callable[[Dict[str, Any]], None]) -> None:
    """Run ``specs`` ``jobs`` at a time on this machine, handing each result to ``on_result`` as it comes.

    Ctrl-C cancels the missions not started, ends the running ones (:func:`end_all_running`), hands over those
    that had finished (not the ended ones: they have no result.json, and ``--resume`` runs them again), and
    raises :class:`MissionsInterrupted`."""
    pool = ThreadPoolExecutor(max_workers=jobs)
    futures = [pool.submit(run_mission, spec, oracles[spec.world.name]) for spec in specs]
    taken: Set[int] = set()
    try:
        for future in as_completed(futures):
            taken.add(id(future))
            on_result(future.result())
    except KeyboardInterrupt:
        for future in futures:
            future.cancel()
        ended = end_all_running()
        for future in futures:
            if id(future) not in taken and future.done() and not future.cancelled() and \
                    not future.result().get("interrupted"):
                on_result(future.result())
        raise MissionsInterrupted(ended) from None
    finally:
        pool.shutdown(wait=True)


def interrupt_on_signals() -> None:
    """SIGTERM (a batch system, ``kill``) ends the running missions as Ctrl-C does; SIGINT is restored too, in
    case the command was started in the background, where shells ignore it."""
    signal.signal(signal.SIGTERM, _raise_interrupt)
    signal.signal(signal.SIGINT, _raise_interrupt)


def _raise_interrupt(signum, frame) -> None:
    raise KeyboardInterrupt


def run_mission(spec: MissionSpec, oracle_s: Optional[float]) -> Dict[str, Any]:
    """Run, score and picture one mission; ``result.json`` and ``map.png`` go to ``spec.folder``."""
    spec.folder.mkdir(parents=True, exist_ok=True)
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_LOG_DIR=str(spec.folder.resolve() / "log"),
               **ALLOCATOR_ENV)
    started = time.monotonic()
    error = None
    with open(spec.folder / "mission.log", "wb") as log:
        if spec.until_found and spec.engine != "inprocess":
            raise ValueError("until_found: only the in-process engine ends a mission once every object is found")
        if spec.engine == "inprocess":  # forked from a server that has the engine imported (forked.py)
            proc: Any = ForkedMission(inprocess_command(spec)[3:], log.name)
        else:
            proc = subprocess.Popen(launch_command(spec, port), stdout=log, stderr=subprocess.STDOUT, env=env,
                                    start_new_session=True)
        with _running_lock:
            _running[port] = proc
        try:
            proc.wait(timeout=spec.wall_limit)
        except subprocess.TimeoutExpired:
            error = f"still running after {spec.wall_limit:.0f} s of wall time: ended"
        finally:
            end_launch(proc, port)
            with _running_lock:
                _running.pop(port, None)
    wall = time.monotonic() - started
    with _running_lock:
        interrupted = port in _ended
        _ended.discard(port)
    if interrupted:  # ended by the evaluator's Ctrl-C: what it wrote is half a mission, not a result
        return {"world": spec.world.name, "policy": spec.name, "seed": spec.seed, "engine": spec.engine,
                "interrupted": True}
    if error is None and not (spec.folder / "report.json").exists():
        tail = (spec.folder / "mission.log").read_text(errors="replace").strip().splitlines()[-5:]
        error = f"{'the mission' if spec.engine == 'inprocess' else 'roslaunch'} exited with {proc.returncode} and " \
                f"no report: " + " / ".join(tail)
    result = mission_result(spec.world, spec.name, spec.seed, spec.folder, wall, oracle_s, error,
                            spec.time_limit)
    result["engine"] = spec.engine
    write_atomic(spec.folder / "result.json", json.dumps(result, indent=2) + "\n")
    _write_picture(spec)
    return result


def _write_picture(spec: MissionSpec) -> None:
    def read(name: str) -> Dict[str, Any]:
        try:
            return json.loads((spec.folder / name).read_text())
        except (OSError, ValueError):
            return {}

    try:
        explored = load_map(spec.folder / "report_map.yaml")
    except (MapFileError, OSError):
        explored = None
    ok, png = cv2.imencode(".png", mission_picture(spec.world, explored, read("report.json"), read("stats.json")))
    if ok:
        write_atomic(spec.folder / "map.png", png.tobytes())
