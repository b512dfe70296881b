"""Score a mission report against the world: which objects were found, how well, what went wrong.

Each reported object is matched to the nearest unmatched true object of its class within
``match_radius``; a report with no such object is a false positive (a repeat of an object
already matched counts as one too). Distances in metres.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Dict, List, Sequence, Tuple

from minitask5.world import World


@dataclass
class Score:
    objects_total: int
    objects_found: int
    false_positives: int
    localisation_errors: List[float] = field(default_factory=list)
    unmatched_reports: List[Dict[str, Any]] = field(default_factory=list)
    matches: List[Tuple[int, int, float]] = field(default_factory=list)  # (report index, object index, m)
    repeats: int = 0  # false positives that lie on an object already matched (the same object twice)

    @property
    def all_found(self) -> bool:
        return self.objects_found == self.objects_total

    @property
    def max_error(self) -> float:
        return max(self.localisation_errors) if self.localisation_errors else math.nan


def score_objects(world: World, reported: Sequence[Dict[str, Any]], match_radius: float = 0.5) -> Score:
    """Match ``reported`` objects (dicts with class, x, y) to ``world``'s targets."""
    objects = list(world.objects)
    remaining = list(range(len(objects)))
    score = Score(objects_total=len(objects), objects_found=0, false_positives=0)
    for number, report in enumerate(reported):
        def distance(i: int) -> float:
            return math.hypot(objects[i].center[0] - report["x"], objects[i].center[1] - report["y"])

        candidates = [(distance(i), i) for i in remaining if objects[i].kind == report["class"]]
        candidates = [c for c in candidates if c[0] <= match_radius]
        if not candidates:
            score.false_positives += 1
            score.unmatched_reports.append(dict(report))
            matched = [i for i in range(len(objects)) if i not in remaining]
            if any(objects[i].kind == report["class"] and distance(i) <= match_radius for i in matched):
                score.repeats += 1
            continue
        error, index = min(candidates)
        remaining.remove(index)
        score.objects_found += 1
        score.localisation_errors.append(error)
        score.matches.append((number, index, error))
    return score
