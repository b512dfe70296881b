"""A World as flat numpy arrays for ray casting, rendering and collision tests.

Every solid (wall, obstacle, object) becomes either a convex quadrilateral (boxes, walls)
or a circle (cylinders). Coordinates are metres in ``map``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import List, Tuple

import numpy as np

from minitask5.common.geometry import Circle
from minitask5.world import World


@dataclass(frozen=True)
class Scene:
    """Solids and tiles of a world as arrays.

    ``box_corners`` (B, 4, 2) m, counter-clockwise; ``box_heights``/``box_colors`` (B,), (B, 3);
    ``circles`` (C, 3) as x, y, radius in m; ``circle_heights``/``circle_colors``;
    ``box_names``/``circle_names`` say what each is (``wall 3``, ``obstacle postbox``, ``red fire_hydrant``);
    ``tile_corners`` (T, 4, 2) m.
    """

    box_corners: np.ndarray
    box_heights: np.ndarray
    box_colors: np.ndarray
    box_names: Tuple[str, ...]
    circles: np.ndarray
    circle_heights: np.ndarray
    circle_colors: np.ndarray
    circle_names: Tuple[str, ...]
    tile_corners: np.ndarray

    def segments(self, min_height: float = 0.0) -> Tuple[np.ndarray, np.ndarray]:
        """Edges (S, 2, 2) of boxes taller than ``min_height`` (m) and the box index of each edge."""
        keep = np.flatnonzero(self.box_heights > min_height)
        corners = self.box_corners[keep]
        starts = corners.reshape(-1, 2)
        ends = np.roll(corners, -1, axis=1).reshape(-1, 2)
        return np.stack([starts, ends], axis=1), np.repeat(keep, 4)

    def circles_taller_than(self, min_height: float) -> Tuple[np.ndarray, np.ndarray]:
        """Circles (K, 3) taller than ``min_height`` (m) and their indices into ``circles``."""
        keep = np.flatnonzero(self.circle_heights > min_height)
        return self.circles[keep], keep


def build_scene(world: World) -> Scene:
    """Flatten ``world`` into a :class:`Scene`."""
    corners: List[np.ndarray] = []
    box_heights: List[float] = []
    box_colors: List[Tuple[float, float, float]] = []
    box_names: List[str] = []
    circles: List[Tuple[float, float, float]] = []
    circle_heights: List[float] = []
    circle_colors: List[Tuple[float, float, float]] = []
    circle_names: List[str] = []
    named = [(f"wall {i}", w) for i, w in enumerate(world.walls)]
    named += [(f"obstacle {o.id}", o) for o in world.obstacles]
    named += [(f"{o.kind} {o.id}", o) for o in world.objects]
    for name, solid in named:
        shape = solid.footprint
        if isinstance(shape, Circle):
            circles.append((shape.center[0], shape.center[1], shape.radius))
            circle_heights.append(solid.height)
            circle_colors.append(solid.color)
            circle_names.append(name)
        else:
            corners.append(_counter_clockwise(shape.as_array()))
            box_heights.append(solid.height)
            box_colors.append(solid.color)
            box_names.append(name)
    tiles = [_counter_clockwise(t.footprint.as_array()) for t in world.tiles]
    return Scene(
        box_corners=np.array(corners, dtype=float).reshape(-1, 4, 2),
        box_heights=np.array(box_heights, dtype=float),
        box_colors=np.array(box_colors, dtype=float).reshape(-1, 3),
        box_names=tuple(box_names),
        circles=np.array(circles, dtype=float).reshape(-1, 3),
        circle_heights=np.array(circle_heights, dtype=float),
        circle_colors=np.array(circle_colors, dtype=float).reshape(-1, 3),
        circle_names=tuple(circle_names),
        tile_corners=np.array(tiles, dtype=float).reshape(-1, 4, 2),
    )


def _counter_clockwise(corners: np.ndarray) -> np.ndarray:
    """The same quadrilateral with its corners in counter-clockwise order."""
    x, y = corners[:, 0], corners[:, 1]
    signed_area = 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
    return corners if signed_area >= 0 else corners[::-1].copy()
