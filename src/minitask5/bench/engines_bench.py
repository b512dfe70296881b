"""The two mission engines on the same missions (issue 18): ``evaluate --engine ros`` (the reference) against
``--engine inprocess``, mission by mission, and the ratio of their mean times to all objects.

The ROS layer should add only transport, so a ratio near 1 (the issue asks for within 15 %) and the same
objects found and the same success say the in-process engine measures what the nodes would do.
"""
from __future__ import annotations

import json
import subprocess
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple

from minitask5.evaluation.results import succeeded

Key = Tuple[str, int]  # (world, seed)


def run_engine(engine: str, worlds: Sequence[str], seeds: int, jobs: int, time_limit: float, out: Path,
               extra: Sequence[str] = (), timeout: Optional[float] = None) -> Dict[Key, Dict[str, Any]]:
    """Run ``evaluate`` with ``engine`` into ``out`` (failing after ``timeout`` wall s if given); each mission's
    result by (world, seed)."""
    command = ["rosrun", "minitask5", "evaluate", "--engine", engine, "--seeds", str(seeds),
               "--jobs", str(jobs), "--time-limit", str(time_limit), "--out", str(out), *extra]
    for world in worlds:
        command += ["--world", world]
    subprocess.run(command, check=True, timeout=timeout)
    missions = json.loads((out / "summary.json").read_text())["missions"]
    return {(m["world"], int(m["seed"])): m for m in missions}


def run_both(worlds: Sequence[str], seeds: int, jobs: int, time_limit: float, out: Path,
             timeout: Optional[float] = None) -> Tuple[Dict[Key, Dict[str, Any]], Dict[Key, Dict[str, Any]]]:
    """The same missions through ROS into ``out``/ros, then in process into ``out``/inprocess (each run failing
    after ``timeout`` wall s if given): (ROS results, in-process results)."""
    return (run_engine("ros", worlds, seeds, jobs, time_limit, out / "ros", timeout=timeout),
            run_engine("inprocess", worlds, seeds, jobs, time_limit, out / "inprocess", timeout=timeout))


def compare(ros: Dict[Key, Dict[str, Any]], inprocess: Dict[Key, Dict[str, Any]]
            ) -> Tuple[List[str], Optional[float], int]:
    """(markdown lines, ratio of the ROS mean time to all objects to the in-process one or None, missions whose
    found objects or success differ) over the missions both engines ran."""
    lines = ["| world | seed | ROS: found, ended, time to all (s) | in process | same |", "|---|---|---|---|---|"]
    times: List[Tuple[float, float]] = []
    differ = 0
    for key in sorted(set(ros) & set(inprocess)):
        a, b = ros[key], inprocess[key]
        same = a["objects_found"] == b["objects_found"] and succeeded(a) == succeeded(b)
        differ += not same
        if a["time_to_all_objects_s"] is not None and b["time_to_all_objects_s"] is not None:
            times.append((a["time_to_all_objects_s"], b["time_to_all_objects_s"]))
        lines.append(f"| {key[0]} | {key[1]} | {_cell(a)} | {_cell(b)} | {'yes' if same else 'NO'} |")
    ratio = None
    if times:
        ratio = sum(t[0] for t in times) / max(sum(t[1] for t in times), 1e-9)
    return lines, ratio, differ


def table_results(folder: Path) -> Dict[str, Dict[Key, Dict[str, Any]]]:
    """An ``evaluate`` folder's results (its missions' result.json, those of a run cut short too) by policy, then
    by (world, seed)."""
    by_policy: Dict[str, Dict[Key, Dict[str, Any]]] = {}
    for path in sorted(folder.glob("*/*/*/result.json")):
        result = json.loads(path.read_text())
        by_policy.setdefault(result["policy"], {})[(result["world"], int(result["seed"]))] = result
    return by_policy


def compare_tables(ros_folder: Path, inprocess_folder: Path) -> List[str]:
    """Markdown comparing two ``evaluate`` runs of the same table (say the 99 missions), policy by policy, over
    the missions both hold: success, the mean time to all objects (ROS / in process), then mission by mission."""
    ros, inprocess = table_results(ros_folder), table_results(inprocess_folder)
    lines: List[str] = []
    for policy in sorted(set(ros) & set(inprocess)):
        rows, ratio, differ = compare(ros[policy], inprocess[policy])
        both = sorted(set(ros[policy]) & set(inprocess[policy]))
        wins = [sum(succeeded(results[key]) for key in both) for results in (ros[policy], inprocess[policy])]
        lines += [f"## {policy}: {len(both)} missions in both", "",
                  f"success: ROS {wins[0]}/{len(both)}, in process {wins[1]}/{len(both)}; mean time to all objects, "
                  f"ROS / in process: {'-' if ratio is None else f'{ratio:.2f}'}; finds or success differ in "
                  f"{differ}", "", *rows, ""]
    return lines


def _cell(result: Dict[str, Any]) -> str:
    time = result["time_to_all_objects_s"]
    return (f"{result['objects_found']}/{result['objects_total']}, {result['finished']}, "
            + ("-" if time is None else f"{time:.1f}"))
