"""Occupancy maps: rasterise a world, and read/write map_server files (PGM + YAML).

A :class:`GridMap` holds ``nav_msgs/OccupancyGrid``-style values (-1 unknown,
0 free, 100 occupied) in an int8 array indexed ``[row, col]`` where row 0 is the
lowest y, as OccupancyGrid's ``data`` is laid out. ``origin`` is the ``map``
frame position (m) of the outer corner of cell (0, 0). No ROS imports.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, Optional, Tuple

import cv2
import numpy as np
import yaml

from minitask5.common.files import write_atomic
from minitask5.common.geometry import Circle, Footprint, Polygon, wrap_angle
from minitask5.robot import WAFFLE
from minitask5.world import World

UNKNOWN, FREE, OCCUPIED = -1, 0, 100
PGM_FREE, PGM_UNKNOWN, PGM_OCCUPIED = 254, 205, 0


class MapFileError(ValueError):
    """A map_server YAML or image is missing or invalid; the message names the file and field."""


def grid_layout_problem(width: int, height: int, data_size: int, resolution: float, origin_x: float,
                        origin_y: float, origin_yaw: float = 0.0) -> Optional[str]:
    """What makes a nav_msgs/OccupancyGrid unusable, naming the field, or None.

    ``data_size`` is len(data); ``origin_yaw`` the heading of info.origin (only an unrotated grid is read).
    """
    if width <= 0 or height <= 0:
        return f"fields info.width and info.height are {width} x {height}; need at least 1 x 1"
    if data_size != width * height:
        return f"field data holds {data_size} values, but info.width {width} x info.height {height} makes " \
               f"{width * height}"
    if not math.isfinite(resolution) or resolution <= 0:
        return f"field info.resolution is {resolution}; must be a positive number of metres"
    if not (math.isfinite(origin_x) and math.isfinite(origin_y) and math.isfinite(origin_yaw)):
        return f"field info.origin is not finite ({origin_x}, {origin_y}, yaw {origin_yaw})"
    if abs(wrap_angle(origin_yaw)) > 1e-3:
        return f"field info.origin is rotated by {origin_yaw:.3f} rad; only unrotated grids are read"
    return None


@dataclass
class GridMap:
    """An occupancy grid: ``data`` int8 (rows = y, cols = x), ``resolution`` m/cell, ``origin`` (x, y) m."""

    data: np.ndarray
    resolution: float
    origin: Tuple[float, float]

    @property
    def height(self) -> int:
        return int(self.data.shape[0])

    @property
    def width(self) -> int:
        return int(self.data.shape[1])

    def cell_of(self, x: float, y: float) -> Tuple[int, int]:
        """(row, col) of the cell holding point (x, y) in ``map``; may lie outside the grid."""
        col = int(math.floor((x - self.origin[0]) / self.resolution))
        row = int(math.floor((y - self.origin[1]) / self.resolution))
        return row, col

    def value_at(self, x: float, y: float) -> int:
        """The value of the cell holding (x, y), or UNKNOWN outside the grid."""
        row, col = self.cell_of(x, y)
        if 0 <= row < self.height and 0 <= col < self.width:
            return int(self.data[row, col])
        return UNKNOWN

    def cell_centers(self) -> Tuple[np.ndarray, np.ndarray]:
        """x and y (m) of every cell centre, each of shape (height, width)."""
        xs = self.origin[0] + (np.arange(self.width) + 0.5) * self.resolution
        ys = self.origin[1] + (np.arange(self.height) + 0.5) * self.resolution
        return np.meshgrid(xs, ys)


# --------------------------------------------------------------------------- rasterising


def _cells_touching(shape: Footprint, cx: np.ndarray, cy: np.ndarray, resolution: float) -> np.ndarray:
    """Mask of the square cells (centres cx, cy; side ``resolution``) that overlap ``shape``."""
    half = resolution / 2.0
    if isinstance(shape, Circle):
        nearest_x = np.clip(shape.center[0], cx - half, cx + half)
        nearest_y = np.clip(shape.center[1], cy - half, cy + half)
        return (nearest_x - shape.center[0]) ** 2 + (nearest_y - shape.center[1]) ** 2 <= shape.radius ** 2
    return _cells_touching_polygon(shape, cx, cy, half)


def _cells_touching_polygon(poly: Polygon, cx: np.ndarray, cy: np.ndarray, half: float) -> np.ndarray:
    """Separating-axis test of a convex polygon against axis-aligned cells of half-side ``half``."""
    v = poly.as_array()
    hit = np.ones(cx.shape, dtype=bool)
    hit &= (cx + half >= v[:, 0].min()) & (cx - half <= v[:, 0].max())
    hit &= (cy + half >= v[:, 1].min()) & (cy - half <= v[:, 1].max())
    edges = np.roll(v, -1, axis=0) - v
    for edge in edges:
        normal = np.array([-edge[1], edge[0]])
        length = float(np.hypot(*normal))
        if length == 0.0:
            continue
        normal /= length
        projected = v @ normal
        centre = cx * normal[0] + cy * normal[1]
        reach = half * (abs(normal[0]) + abs(normal[1]))
        hit &= (centre + reach >= projected.min()) & (centre - reach <= projected.max())
    return hit


def rasterize_world(world: World, resolution: float = 0.05, margin: float = 0.5,
                    min_height: float = WAFFLE.scan_height) -> GridMap:
    """The map a perfect laser SLAM would make of ``world``.

    Cells overlapping a wall, obstacle or object taller than ``min_height`` (m, the
    scan plane) are occupied; free cells connected to the spawn are free; the rest
    (outside the arena, inside solids) is unknown. ``margin`` (m) pads the extent.
    """
    if resolution <= 0:
        raise ValueError(f"resolution must be positive, got {resolution}")
    xmin, ymin, xmax, ymax = world.bounds(margin)
    width = int(math.ceil((xmax - xmin) / resolution))
    height = int(math.ceil((ymax - ymin) / resolution))
    grid = GridMap(np.full((height, width), UNKNOWN, dtype=np.int8), resolution, (xmin, ymin))
    cx, cy = grid.cell_centers()
    occupied = np.zeros((height, width), dtype=bool)
    for solid in world.solids():
        if solid.height > min_height:
            occupied |= _cells_touching(solid.footprint, cx, cy, resolution)
    open_cells = (~occupied).astype(np.uint8)
    _, labels = cv2.connectedComponents(open_cells, connectivity=4)
    row, col = grid.cell_of(world.robot_pose.x, world.robot_pose.y)
    spawn_label = labels[row, col] if open_cells[row, col] else -1
    grid.data[labels == spawn_label] = FREE
    grid.data[occupied] = OCCUPIED
    return grid


def rasterize_tiles(world: World, resolution: float = 0.05, margin: float = 0.5) -> GridMap:
    """A keepout grid of ``world``'s blue tiles: 100 in every cell a tile overlaps, 0 elsewhere."""
    xmin, ymin, xmax, ymax = world.bounds(margin)
    width = int(math.ceil((xmax - xmin) / resolution))
    height = int(math.ceil((ymax - ymin) / resolution))
    grid = GridMap(np.zeros((height, width), dtype=np.int8), resolution, (xmin, ymin))
    cx, cy = grid.cell_centers()
    for tile in world.tiles:
        grid.data[_cells_touching(tile.footprint, cx, cy, resolution)] = OCCUPIED
    return grid


# --------------------------------------------------------------------------- map_server files


def grid_to_pgm_pixels(grid: GridMap) -> np.ndarray:
    """map_server image pixels (uint8, row 0 = top = highest y) for ``grid``."""
    pixels = np.full(grid.data.shape, PGM_UNKNOWN, dtype=np.uint8)
    pixels[grid.data == FREE] = PGM_FREE
    pixels[grid.data >= 65] = PGM_OCCUPIED
    return np.flipud(pixels)


def save_map(grid: GridMap, out_dir: os.PathLike | str, name: str) -> Path:
    """Write ``name.pgm`` and ``name.yaml`` (map_server format) into ``out_dir``; returns the YAML path."""
    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    pixels = grid_to_pgm_pixels(grid)
    header = f"P5\n# minitask5 map {name}\n{grid.width} {grid.height}\n255\n".encode("ascii")
    write_atomic(folder / f"{name}.pgm", header + pixels.tobytes())
    meta = {
        "image": f"{name}.pgm",
        "resolution": float(grid.resolution),
        "origin": [float(grid.origin[0]), float(grid.origin[1]), 0.0],
        "negate": 0,
        "occupied_thresh": 0.65,
        "free_thresh": 0.196,
        "mode": "trinary",
    }
    yaml_path = folder / f"{name}.yaml"
    write_atomic(yaml_path, yaml.safe_dump(meta, sort_keys=False).encode("utf-8"))
    return yaml_path


def _meta_field(meta: Dict[str, Any], source: str, field: str, kind: type) -> Any:
    if field not in meta:
        raise MapFileError(f"{source}: field '{field}': missing required field")
    value = meta[field]
    if kind is float and isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value)
    if kind is list and isinstance(value, list) and len(value) == 3:
        return [float(v) for v in value]
    if kind is str and isinstance(value, str):
        return value
    raise MapFileError(f"{source}: field '{field}': wrong type {type(value).__name__} ({value!r})")


def load_map(yaml_path: os.PathLike | str) -> GridMap:
    """Read a map_server map (YAML + PGM/PNG image) as map_server's trinary mode does."""
    source = str(yaml_path)
    try:
        meta = yaml.safe_load(Path(yaml_path).read_text(encoding="utf-8"))
    except OSError as err:
        raise MapFileError(f"{source}: cannot read map file: {err.strerror or err}") from err
    except yaml.YAMLError as err:
        raise MapFileError(f"{source}: not valid YAML: {err}") from err
    if not isinstance(meta, dict):
        raise MapFileError(f"{source}: must be a mapping of map_server fields")
    image_name = _meta_field(meta, source, "image", str)
    resolution = _meta_field(meta, source, "resolution", float)
    origin = _meta_field(meta, source, "origin", list)
    if resolution <= 0:
        raise MapFileError(f"{source}: field 'resolution': must be positive, got {resolution}")
    occupied_thresh = float(meta.get("occupied_thresh", 0.65))
    free_thresh = float(meta.get("free_thresh", 0.196))
    negate = bool(meta.get("negate", 0))
    image_path = Path(image_name)
    if not image_path.is_absolute():
        image_path = Path(yaml_path).parent / image_path
    pixels = cv2.imread(str(image_path), cv2.IMREAD_GRAYSCALE)
    if pixels is None:
        raise MapFileError(f"{source}: field 'image': cannot read image {image_path}")
    shade = pixels.astype(float) / 255.0
    occupancy = shade if negate else 1.0 - shade
    data = np.full(pixels.shape, UNKNOWN, dtype=np.int8)
    data[occupancy > occupied_thresh] = OCCUPIED
    data[occupancy < free_thresh] = FREE
    if abs(origin[2]) > 1e-9:
        raise MapFileError(f"{source}: field 'origin': rotated maps (yaw {origin[2]}) are not supported")
    return GridMap(np.flipud(data).copy(), resolution, (origin[0], origin[1]))
