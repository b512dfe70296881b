"""Summaries of many mission results: per world and policy, and per policy over all worlds.

Success means all objects found, no collision, no tile entry, no false report and no premature
end (a mission that ended by itself with over 1 m^2 of reachable floor unseen; listed apart). Figures are
means with sample standard deviations; time-to-all-objects is compared with the ``original``
policy's on the same worlds (over the missions that found all, and with every mission that did
not counted at its time limit), and with the oracle's time (evaluation/oracle.py).
"""
from __future__ import annotations

from collections import OrderedDict
from typing import Any, Dict, List, Optional, Sequence

from minitask5.evaluation.results import mean_std, succeeded, time_or_limit

FIGURES = ("sim_time_s", "wall_time_s", "path_length_m", "coverage", "camera_coverage", "unseen_laser_m2",
           "unseen_camera_m2", "false_positives",
           "collisions", "tile_entries", "max_localisation_error_m", "time_to_all_objects_s", "oracle_time_s")


def _group(results: Sequence[Dict[str, Any]], policy: str, worlds: Optional[Sequence[str]] = None
           ) -> Dict[str, Any]:
    chosen = [r for r in results if r["policy"] == policy and (worlds is None or r["world"] in worlds)]
    summary: Dict[str, Any] = {"policy": policy, "missions": len(chosen),
                               "success_rate": round(sum(map(succeeded, chosen)) / len(chosen), 3) if chosen else None,
                               "finished": dict(sorted(_count(r["finished"] for r in chosen).items())),
                               "objects_found": sum(r["objects_found"] for r in chosen),
                               "objects_total": sum(r["objects_total"] for r in chosen),
                               "premature": sum(bool(r.get("premature")) for r in chosen)}
    for name in FIGURES:
        summary[name] = mean_std(r.get(name) for r in chosen)
    summary["time_vs_oracle"] = _ratio(chosen, lambda r: r.get("oracle_time_s"))
    return summary


def _count(values) -> Dict[str, int]:
    counts: Dict[str, int] = {}
    for value in values:
        counts[str(value)] = counts.get(str(value), 0) + 1
    return counts


def _ratio(chosen: Sequence[Dict[str, Any]], baseline) -> Optional[float]:
    """Mean over missions with all objects found of time-to-all / baseline(mission)."""
    ratios = [r["time_to_all_objects_s"] / baseline(r) for r in chosen
              if r.get("time_to_all_objects_s") is not None and baseline(r)]
    return round(sum(ratios) / len(ratios), 3) if ratios else None


def _vs_original(results: Sequence[Dict[str, Any]], group: Dict[str, Any], worlds: Sequence[str],
                 time_of=lambda r: r["time_to_all_objects_s"]) -> Optional[float]:
    """Mean time-to-all of a policy over the mean of the original policy, world by world, averaged.

    ``time_of`` reads a mission's time: by default only missions that found all objects count.
    """
    ratios = []
    for world in worlds:
        ours = mean_std(time_of(r) for r in results
                        if r["world"] == world and r["policy"] == group["policy"])["mean"]
        original = mean_std(time_of(r) for r in results
                            if r["world"] == world and r["policy"] == "original")["mean"]
        if ours is not None and original:
            ratios.append(ours / original)
    return round(sum(ratios) / len(ratios), 3) if ratios else None


def _compare(results: Sequence[Dict[str, Any]], group: Dict[str, Any], worlds: Sequence[str]) -> None:
    group["time_vs_original"] = _vs_original(results, group, worlds)
    group["time_vs_original_at_limit"] = _vs_original(results, group, worlds, time_or_limit)


def summarise(results: Sequence[Dict[str, Any]]) -> Dict[str, Any]:
    """summary.json content: per world and policy, and per policy over all worlds and over generated ones."""
    worlds = list(OrderedDict.fromkeys(r["world"] for r in results))
    policies = list(OrderedDict.fromkeys(r["policy"] for r in results))
    generated = [w for w in worlds if w.startswith("generated_")]
    listed = ("world", "policy", "seed", "finished", "unseen_laser_m2", "unseen_camera_m2", "unreached")
    out: Dict[str, Any] = {"per_world": [], "per_policy": [], "generated_worlds": generated,
                           "premature": [{k: r.get(k) for k in listed} for r in results if r.get("premature")]}
    for world in worlds:
        for policy in policies:
            group = _group(results, policy, [world])
            if group["missions"]:
                group["world"] = world
                _compare(results, group, [world])
                out["per_world"].append(group)
    for scope, chosen in (("all", worlds), ("generated", generated)):
        if not chosen:
            continue
        for policy in policies:
            group = _group(results, policy, chosen)
            if group["missions"]:
                group["scope"] = scope
                _compare(results, group, chosen)
                out["per_policy"].append(group)
    return out


def _cell(figure: Dict[str, Any], digits: int = 1) -> str:
    if figure["mean"] is None:
        return "-"
    return f"{figure['mean']:.{digits}f} ± {figure['std']:.{digits}f}"


def _plain(value: Optional[float], digits: int = 2) -> str:
    return "-" if value is None else f"{value:.{digits}f}"


def markdown(summary: Dict[str, Any], command: str = "") -> str:
    """summary.md: a table per scope, one row per world (or scope) and policy."""
    header = ("| {first} | policy | missions | success | found | time to all objects (s) | vs original "
              "| vs original, misses at limit | vs oracle | sim time (s) | coverage | false | collisions "
              "| tile entries | premature | finished |")
    rule = "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    lines: List[str] = ["# Mission evaluation", ""]
    if command:
        lines += [f"Made by `{command}`.", ""]
    lines += ["Time ratios are per world, then averaged: `vs original` over the missions that found every object, "
              "`misses at limit` with each mission that did not counted at its time limit.", ""]
    for title, rows, first in (("Per policy", summary["per_policy"], "scope"),
                               ("Per world", summary["per_world"], "world")):
        if not rows:
            continue
        lines += [f"## {title}", "", header.format(first=first), rule]
        for row in rows:
            lines.append(
                f"| {row.get(first)} | {row['policy']} | {row['missions']} | {100 * row['success_rate']:.0f} % "
                f"| {row['objects_found']}/{row['objects_total']} | {_cell(row['time_to_all_objects_s'])} "
                f"| {_plain(row['time_vs_original'])} | {_plain(row.get('time_vs_original_at_limit'))} "
                f"| {_plain(row['time_vs_oracle'])} | {_cell(row['sim_time_s'])} "
                f"| {_cell(row['coverage'], 2)} | {_cell(row['false_positives'])} | {_cell(row['collisions'])} "
                f"| {_cell(row['tile_entries'])} | {row.get('premature', 0)} "
                f"| {', '.join(f'{k} {v}' for k, v in row['finished'].items())} |")
        lines.append("")
    lines += _premature_lines(summary.get("premature", []))
    return "\n".join(lines)


def _premature_lines(ends: Sequence[Dict[str, Any]]) -> List[str]:
    """The missions that ended by themselves too soon: a failure each, listed with what they left."""
    if not ends:
        return []
    lines = ["## Premature ends", "",
             "Missions that ended by themselves with over 1 m^2 of reachable floor never seen by the laser "
             "(true floor) or by the camera (the explorer's own count); each is a failure.", "",
             "| world | policy | seed | finished | unseen by laser (m^2) | unseen by camera (m^2) | unreached |",
             "|---|---|---|---|---|---|---|"]
    for end in ends:
        unreached = "; ".join(f"({u['x']:.1f}, {u['y']:.1f}) {u['area_m2']:.1f} m^2: {u['why']}"
                              for u in end.get("unreached") or []) or "-"
        lines.append(f"| {end['world']} | {end['policy']} | {end['seed']} | {end['finished']} "
                     f"| {_plain(end['unseen_laser_m2'])} | {_plain(end['unseen_camera_m2'])} | {unreached} |")
    return lines + [""]
