"""Missions as Ray tasks (``evaluate --ray``, ``tune --ray``): on a local Ray instance or an existing cluster.

Ray is an optional extra, imported only here and only when asked for. Each mission is one task of one CPU:
the task gets the mission's input files (world, policy, simulator and navigator parameters) as bytes, runs
the mission with :func:`runner.run_mission` in a folder of its own on the worker, and returns its result and
every file the mission left; the driver writes them into the mission's folder under ``--out``, as a local
run would, as each task ends. So a worker needs minitask5 (and ROS, for ``--engine ros``) installed, but
none of the driver's files. Ctrl-C cancels the tasks (each ends its mission by PID) and keeps what finished.
"""
from __future__ import annotations

import dataclasses
import tempfile
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Tuple

from minitask5.common.files import write_atomic
from minitask5.evaluation.runner import POLICY_FILES, MissionSpec, run_mission

INSTALL_HINT = ("Ray is not installed: 'pip install ray' (on Debian 12, where pip may not install into the system "
                "Python: tools/ray_venv.sh makes .ws/ray-venv, a venv that also sees the ROS packages, with Ray in "
                "it; run '.ws/ray-venv/bin/python scripts/evaluate --ray ...')")
LOCAL = "local"  # --ray with no address: a Ray instance started here for the run

Files = Dict[str, bytes]  # a folder's files: path relative to it -> content


def ray_problem() -> Optional[str]:
    """Why ``--ray`` cannot run here (Ray not importable, and how to install it), or None."""
    try:
        import ray  # noqa: F401
    except ImportError:
        return INSTALL_HINT
    return None


def _inputs(spec: MissionSpec) -> Tuple[MissionSpec, Files]:
    """``spec`` with its input files renamed into a worker folder's ``inputs/``, and those files' contents."""
    world = f"inputs/world/{Path(spec.world_path).name}"  # a world without a name is named after its file
    files: Files = {world: Path(spec.world_path).read_bytes()}
    changes: Dict[str, Any] = {"world_path": Path(world), "folder": Path("mission")}
    if spec.policy not in POLICY_FILES:  # a policy YAML of the driver's, under its own name (results name it so)
        relative = f"inputs/policy/{Path(spec.policy).name}"
        files[relative] = Path(spec.policy).read_bytes()
        changes["policy"] = relative
    for field in ("sim_params", "navigator_params"):
        path = getattr(spec, field)
        if path is not None:
            files[f"inputs/{field}.yaml"] = Path(path).read_bytes()
            changes[field] = Path(f"inputs/{field}.yaml")
    return dataclasses.replace(spec, **changes), files


def _rooted(spec: MissionSpec, root: Path) -> MissionSpec:
    """``spec``'s relative paths (from :func:`_inputs`) under ``root``."""
    changes: Dict[str, Any] = {"world_path": root / spec.world_path, "folder": root / spec.folder}
    if spec.policy.startswith("inputs/"):
        changes["policy"] = str(root / spec.policy)
    for field in ("sim_params", "navigator_params"):
        if getattr(spec, field) is not None:
            changes[field] = root / getattr(spec, field)
    return dataclasses.replace(spec, **changes)


def run_on_worker(spec: MissionSpec, files: Files, oracle_s: Optional[float]) -> Tuple[Dict[str, Any], Files]:
    """The task: write ``files``, run the mission in a temporary folder, return its result and its files."""
    with tempfile.TemporaryDirectory(prefix="minitask5-mission-") as tmp:
        root = Path(tmp)
        for relative, content in files.items():
            (root / relative).parent.mkdir(parents=True, exist_ok=True)
            (root / relative).write_bytes(content)
        rooted = _rooted(spec, root)
        result = run_mission(rooted, oracle_s)
        folder = rooted.folder
        left = {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}
    return result, left


class RayRunner:
    """Runs missions as Ray tasks on the instance at ``address`` (``LOCAL``: one started here with ``jobs``
    CPUs); :meth:`run` streams results back, writing each mission's files into its folder."""

    def __init__(self, address: str = LOCAL, jobs: int = 1):
        import ray

        self.ray = ray
        if address == LOCAL:
            ray.init(num_cpus=jobs, include_dashboard=False, log_to_driver=False, configure_logging=False,
                     object_store_memory=200 * 1024 * 1024)
        else:
            ray.init(address=address, log_to_driver=False, configure_logging=False)
        self.task = ray.remote(num_cpus=1, max_retries=0)(run_on_worker)

    def workers(self) -> int:
        """CPUs the instance offers: missions that run at once."""
        return int(self.ray.cluster_resources().get("CPU", 0))

    def run(self, specs: List[MissionSpec], oracles: Dict[str, float],
            on_result: Callable[[Dict[str, Any]], None] = lambda result: None) -> List[Dict[str, Any]]:
        """Run ``specs``; each result (in the order they end) goes to ``on_result`` and into the list returned.
        Ctrl-C cancels what is left (each task ends its mission) and raises KeyboardInterrupt."""
        pending: Dict[Any, MissionSpec] = {}
        for spec in specs:
            moved, files = _inputs(spec)
            pending[self.task.remote(moved, files, oracles.get(spec.world.name))] = spec
        results: List[Dict[str, Any]] = []
        try:
            while pending:
                ready, _ = self.ray.wait(list(pending), num_returns=1)
                spec = pending.pop(ready[0])
                result, files = self.ray.get(ready[0])
                _write_folder(spec.folder, files)
                results.append(result)
                on_result(result)
        except KeyboardInterrupt:
            for ref in pending:
                self.ray.cancel(ref)
            raise
        return results

    def shutdown(self) -> None:
        self.ray.shutdown()


def _write_folder(folder: Path, files: Files) -> None:
    """Write a mission's files into ``folder`` (result.json last and atomically: it marks the mission done)."""
    for relative in sorted(files, key=lambda name: name == "result.json"):
        path = folder / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(path, files[relative])
