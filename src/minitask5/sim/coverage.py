"""Which floor the laser truly looked at: every cell a published beam crossed, from the true laser pose.

The evaluation asks whether a mission that ended by itself left reachable floor unseen. Measured on
the explorer's own map, that question mixes two things once nothing corrects drift but the explorer
(the real-TurtleBot3 profile): floor never looked at, and floor looked at but mapped a few cm off, a
strip along a wall that the map puts short of it. This grid answers the first alone: what any
explorer could have mapped from the beams it got. A beam with a return counts up to its reading; a
beam that read "no return" because nothing lay within ``range_max`` counts up to ``range_max``; a
return lost to noise (dark, grazing, a dropout) counts for nothing. Cells on the world's raster
(``world.bounds(0.5)``, 0.05 m, as the evaluation's true map), rows with y, columns with x.
"""
from __future__ import annotations

import math
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from minitask5.common.geometry import Pose, wrap_angle
from minitask5.common.gridgeom import GridGeometry
from minitask5.sim import kernels
from minitask5.world import World

RESOLUTION = 0.05  # m, the evaluation's true map
MARGIN = 0.5  # m round the world's solids, as the true map
MARK_EVERY_XY = 0.05  # m the laser moves between two scans that are marked (a still robot adds nothing new)
MARK_EVERY_YAW = 0.05  # rad


def world_geometry(world: World, resolution: float = RESOLUTION, margin: float = MARGIN) -> GridGeometry:
    """The grid the evaluation rasterises ``world`` on (maps.rasterize_world's extent)."""
    xmin, ymin, xmax, ymax = world.bounds(margin)
    return GridGeometry(resolution, xmin, ymin, int(math.ceil((xmax - xmin) / resolution)),
                        int(math.ceil((ymax - ymin) / resolution)))


class LaserCoverage:
    """The cells (bool, ``geometry.shape``) the laser's beams crossed or ended in."""

    def __init__(self, geometry: GridGeometry):
        self.geometry = geometry
        self.seen = np.zeros(geometry.shape, dtype=bool)
        self._marked_at: Optional[Pose] = None

    def due(self, pose: Pose) -> bool:
        """Whether a scan from ``pose`` would be marked (the first, or the laser moved since the last)."""
        return self._marked_at is None or _moved(self._marked_at, pose)

    def add(self, pose: Pose, angles: np.ndarray, lengths: np.ndarray) -> None:
        """Mark the beams of one scan from the true laser ``pose`` (map, m and rad): beam i at ``angles[i]``
        (rad, laser frame) looked ``lengths[i]`` m far (0 for a beam that saw nothing)."""
        looked = lengths > 0.0
        if not looked.any():
            return
        self._marked_at = pose
        step = self.geometry.resolution / 2.0
        along = np.arange(0.0, float(lengths[looked].max()) + step, step)  # (S,) m from the laser
        heading = angles[looked] + pose[2]
        g = self.geometry
        if kernels.COMPILED:
            kernels.mark_beams(self.seen, pose[0], pose[1], np.cos(heading), np.sin(heading), lengths[looked], along,
                               g.origin_x, g.origin_y, g.resolution)
            return
        reach = np.minimum(along[None, :], lengths[looked, None])  # (B, S): past a beam's end, its end again
        # cells_of per axis, without stacking the (B x S, 2) points
        cols = np.floor((pose[0] + np.cos(heading)[:, None] * reach - g.origin_x) / g.resolution).astype(np.int64)
        rows = np.floor((pose[1] + np.sin(heading)[:, None] * reach - g.origin_y) / g.resolution).astype(np.int64)
        inside = g.inside(rows, cols)
        self.seen.flat[rows[inside] * g.width + cols[inside]] = True

    def as_dict(self) -> Dict[str, Any]:
        """JSON-ready: the geometry and the seen cells as runs (start, length) over the row-major cells."""
        g = self.geometry
        return {"resolution": g.resolution, "origin": [g.origin_x, g.origin_y], "width": g.width, "height": g.height,
                "runs": _runs(self.seen.ravel())}


def coverage_from_dict(data: Dict[str, Any]) -> Tuple[GridGeometry, np.ndarray]:
    """The geometry and seen cells of :meth:`LaserCoverage.as_dict`'s output; ValueError when malformed."""
    try:
        geometry = GridGeometry(float(data["resolution"]), float(data["origin"][0]), float(data["origin"][1]),
                                int(data["width"]), int(data["height"]))
        runs = np.asarray(data["runs"], dtype=np.int64).reshape(-1, 2)
    except (KeyError, TypeError, IndexError, ValueError) as err:
        raise ValueError(f"laser_seen: {err!r}") from err
    flat = np.zeros(geometry.width * geometry.height, dtype=bool)
    for start, length in runs:
        if start < 0 or length < 0 or start + length > flat.size:
            raise ValueError(f"laser_seen: run ({start}, {length}) outside the {flat.size} cells")
        flat[start:start + length] = True
    return geometry, flat.reshape(geometry.shape)


def _runs(flat: np.ndarray) -> List[List[int]]:
    """Runs of True in a 1-D bool array as [start, length] pairs."""
    padded = np.concatenate([[False], flat, [False]]).astype(np.int8)
    edges = np.flatnonzero(np.diff(padded))
    return [[int(s), int(e - s)] for s, e in zip(edges[0::2], edges[1::2])]


def _moved(a: Pose, b: Pose) -> bool:
    return math.hypot(b[0] - a[0], b[1] - a[1]) >= MARK_EVERY_XY or abs(wrap_angle(b[2] - a[2])) >= MARK_EVERY_YAW
