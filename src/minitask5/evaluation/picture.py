"""A mission at a glance: the true world under the explored grid, the path, true and reported
objects, tiles and collision marks, as a BGR image (north up)."""
from __future__ import annotations

from typing import Any, Dict, Optional, Sequence

import cv2
import numpy as np

from minitask5.common.gridgeom import GridGeometry, resample_nearest
from minitask5.maps import FREE, OCCUPIED, UNKNOWN, GridMap, rasterize_tiles, rasterize_world
from minitask5.world import World

BGR = {"red": (40, 40, 220), "green": (40, 170, 40)}


def mission_picture(world: World, explored: Optional[GridMap], report: Dict[str, Any],
                    stats: Dict[str, Any], scale: int = 4) -> np.ndarray:
    """The picture: explored free cells white, unexplored floor light grey, walls dark (true walls the
    explorer never mapped lighter), tiles blue, the path magenta, true objects as rings, reported ones
    as dots with their labels, collisions and tile entries as black crosses."""
    truth = rasterize_world(world, 0.05)
    tiles = rasterize_tiles(world, 0.05).data == OCCUPIED
    image = np.full(truth.data.shape + (3,), 235, np.uint8)
    image[truth.data == FREE] = (200, 200, 200)
    image[truth.data == OCCUPIED] = (120, 120, 120)
    if explored is not None:
        source = GridGeometry(explored.resolution, explored.origin[0], explored.origin[1], explored.width,
                              explored.height)
        target = GridGeometry(truth.resolution, truth.origin[0], truth.origin[1], truth.width, truth.height)
        seen = resample_nearest(explored.data, source, target, UNKNOWN)
        image[seen == FREE] = (255, 255, 255)
        image[seen == OCCUPIED] = (30, 30, 30)
    image[tiles] = (230, 140, 40)
    image = cv2.resize(np.flipud(image), None, fx=scale, fy=scale, interpolation=cv2.INTER_NEAREST)

    def pixel(x: float, y: float):
        return (int((x - truth.origin[0]) / truth.resolution * scale),
                int((truth.height - (y - truth.origin[1]) / truth.resolution) * scale))

    path: Sequence[Sequence[float]] = report.get("path", [])
    if len(path) > 1:
        cv2.polylines(image, [np.array([pixel(x, y) for x, y in path], np.int32)], False, (200, 60, 200), 2)
    for obj in world.objects:
        cv2.circle(image, pixel(*obj.center), 5 * scale, BGR[obj.kind], 2)
    for obj in report.get("objects", []):
        centre = pixel(obj["x"], obj["y"])
        cv2.circle(image, centre, 2 * scale, BGR.get(obj["class"], (0, 0, 0)), -1)
        cv2.putText(image, f"{obj['class']} {obj['number']}", (centre[0] + 6 * scale, centre[1]),
                    cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 1, cv2.LINE_AA)
    for event in stats.get("contacts", []) + stats.get("entries", []):
        x, y = pixel(event["x"], event["y"])
        cv2.drawMarker(image, (x, y), (0, 0, 0), cv2.MARKER_TILTED_CROSS, 6 * scale, 2)
    return image
