"""World files (format 1): load, validate and resolve them.

A world is one YAML file (see docs/world-format.md) that the simulator, the map
exporter and the evaluator read. The explorer never reads it: it must not see
ground truth. Units are metres and radians in the ``map`` frame (REP-103).

Every error is a :class:`WorldError` whose message names the file, the entry
(``objects[2] (id 'fire_hydrant')``) and the field.
"""
from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, Iterable, List, Mapping, NoReturn, Optional, Sequence, Tuple

import yaml

from minitask5.common.geometry import Circle, Footprint, Point, Polygon, rectangle

Color = Tuple[float, float, float]

DEFAULT_COLOR: Color = (0.5, 0.5, 0.5)
KIND_COLORS: Dict[str, Color] = {"red": (0.8, 0.05, 0.05), "green": (0.0, 0.7, 0.0)}
TILE_COLOR: Color = (0.0, 0.0, 1.0)
DEFAULT_WALL_HEIGHT = 2.5  # m
NAME_PATTERN = re.compile(r"^[a-z0-9_]+$")
WORLD_PATH_ENV = "MINITASK5_WORLD_PATH"


class WorldError(ValueError):
    """A world file is missing, unreadable or invalid; the message names file, entry and field."""


@dataclass(frozen=True)
class Pose2D:
    """A planar pose: position (m) and heading (rad) in ``map``."""

    x: float
    y: float
    yaw: float


@dataclass(frozen=True)
class Wall:
    """A static, tall, laser-visible box: ``size`` is (length along its x, thickness), m."""

    center: Point
    size: Tuple[float, float]
    yaw: float
    height: float
    color: Color

    @property
    def footprint(self) -> Polygon:
        return rectangle(self.center, self.size, self.yaw)


@dataclass(frozen=True)
class Solid:
    """A box or cylinder standing on the floor: an obstacle or a target object.

    ``size`` (m, full extent before ``yaw``) is set for boxes, ``radius`` (m) for cylinders.
    ``kind`` is ``red`` or ``green`` for targets and ``None`` for obstacles.
    """

    id: str
    shape: str
    center: Point
    size: Optional[Tuple[float, float]]
    radius: Optional[float]
    yaw: float
    height: float
    color: Color
    kind: Optional[str] = None

    @property
    def footprint(self) -> Footprint:
        if self.shape == "cylinder":
            assert self.radius is not None
            return Circle(self.center, self.radius)
        assert self.size is not None
        return rectangle(self.center, self.size, self.yaw)


@dataclass(frozen=True)
class Tile:
    """A flat blue floor tile: drivable, but the robot must never enter it."""

    center: Point
    size: Tuple[float, float]
    yaw: float
    color: Color

    @property
    def footprint(self) -> Polygon:
        return rectangle(self.center, self.size, self.yaw)


@dataclass(frozen=True)
class World:
    """A whole world: spawn pose, walls, obstacles, target objects and tiles."""

    name: str
    robot_pose: Pose2D
    walls: Tuple[Wall, ...]
    obstacles: Tuple[Solid, ...]
    objects: Tuple[Solid, ...]
    tiles: Tuple[Tile, ...]
    source: str = "<memory>"

    def solids(self) -> Tuple[Any, ...]:
        """Everything the robot can collide with: walls, obstacles and objects."""
        return self.walls + self.obstacles + self.objects

    def bounds(self, margin: float = 0.0) -> Tuple[float, float, float, float]:
        """Bounds (xmin, ymin, xmax, ymax) of every shape and the spawn, grown by ``margin`` m."""
        boxes = [s.footprint.bounds() for s in self.solids() + self.tiles]
        boxes.append((self.robot_pose.x, self.robot_pose.y, self.robot_pose.x, self.robot_pose.y))
        xmin = min(b[0] for b in boxes) - margin
        ymin = min(b[1] for b in boxes) - margin
        xmax = max(b[2] for b in boxes) + margin
        ymax = max(b[3] for b in boxes) + margin
        return xmin, ymin, xmax, ymax


# --------------------------------------------------------------------------- validation


class _Entry:
    """Reads fields of one YAML mapping and raises errors that say where they are."""

    def __init__(self, source: str, where: str, data: Any, allowed: Iterable[str]):
        self.source = source
        self.where = where
        if not isinstance(data, dict):
            self.fail(None, f"must be a mapping, got {_describe(data)}")
        self.data: Dict[str, Any] = data
        entry_id = data.get("id")
        if isinstance(entry_id, str):
            self.where = f"{where} (id '{entry_id}')"
        unknown = sorted(str(k) for k in data if k not in allowed)
        if unknown:
            self.fail(unknown[0], f"unknown key (allowed: {', '.join(sorted(allowed))})")

    def fail(self, field: Optional[str], problem: str) -> NoReturn:
        location = f"{self.source}: {self.where}"
        if field is not None:
            location += f": field '{field}'"
        raise WorldError(f"{location}: {problem}")

    def has(self, field: str) -> bool:
        return field in self.data

    def raw(self, field: str, required: bool) -> Any:
        if field not in self.data:
            if required:
                self.fail(field, "missing required field")
            return None
        return self.data[field]

    def number(self, field: str, default: Optional[float] = None, positive: bool = False) -> float:
        value = self.raw(field, required=default is None)
        if value is None:
            assert default is not None
            return default
        if not _is_number(value):
            self.fail(field, f"must be a number, got {_describe(value)}")
        if positive and value <= 0:
            self.fail(field, f"must be positive, got {value}")
        return float(value)

    def vector(self, field: str, length: int, default: Optional[Sequence[float]] = None,
               positive: bool = False, unit_range: bool = False) -> Tuple[float, ...]:
        value = self.raw(field, required=default is None)
        if value is None:
            assert default is not None
            return tuple(default)
        if not isinstance(value, list) or len(value) != length or not all(_is_number(v) for v in value):
            self.fail(field, f"must be a list of {length} numbers, got {_describe(value)}")
        if positive and any(v <= 0 for v in value):
            self.fail(field, f"every value must be positive, got {value}")
        if unit_range and any(v < 0 or v > 1 for v in value):
            self.fail(field, f"every value must lie in [0, 1], got {value}")
        return tuple(float(v) for v in value)

    def choice(self, field: str, options: Sequence[str]) -> str:
        value = self.raw(field, required=True)
        if value not in options:
            self.fail(field, f"must be one of {', '.join(options)}, got {_describe(value)}")
        return str(value)

    def identifier(self, field: str) -> str:
        value = self.raw(field, required=True)
        if not isinstance(value, str) or not value:
            self.fail(field, f"must be a non-empty string, got {_describe(value)}")
        return str(value)


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _describe(value: Any) -> str:
    text = repr(value)
    if len(text) > 60:
        text = text[:57] + "..."
    return f"{type(value).__name__} {text}"


_WALL_KEYS = ("center", "size", "yaw", "height", "color")
_SOLID_KEYS = ("id", "shape", "center", "size", "radius", "yaw", "height", "color")
_TILE_KEYS = ("center", "size", "yaw", "color")
_TOP_KEYS = ("name", "robot", "walls", "obstacles", "objects", "tiles")


def _parse_wall(entry: _Entry) -> Wall:
    size = entry.vector("size", 2, positive=True)
    return Wall(
        center=entry.vector("center", 2),  # type: ignore[arg-type]
        size=size,  # type: ignore[arg-type]
        yaw=entry.number("yaw", 0.0),
        height=entry.number("height", DEFAULT_WALL_HEIGHT, positive=True),
        color=entry.vector("color", 3, DEFAULT_COLOR, unit_range=True),  # type: ignore[arg-type]
    )


def _parse_solid(entry: _Entry, kind: Optional[str]) -> Solid:
    shape = entry.choice("shape", ("box", "cylinder"))
    if shape == "box":
        if entry.has("radius"):
            entry.fail("radius", "a box takes 'size', not 'radius'")
        size: Optional[Tuple[float, ...]] = entry.vector("size", 2, positive=True)
        radius = None
    else:
        if entry.has("size"):
            entry.fail("size", "a cylinder takes 'radius', not 'size'")
        size = None
        radius = entry.number("radius", positive=True)
    default_color = KIND_COLORS[kind] if kind else DEFAULT_COLOR
    return Solid(
        id=entry.identifier("id"),
        shape=shape,
        center=entry.vector("center", 2),  # type: ignore[arg-type]
        size=size,  # type: ignore[arg-type]
        radius=radius,
        yaw=entry.number("yaw", 0.0),
        height=entry.number("height", positive=True),
        color=entry.vector("color", 3, default_color, unit_range=True),  # type: ignore[arg-type]
        kind=kind,
    )


def _parse_tile(entry: _Entry) -> Tile:
    return Tile(
        center=entry.vector("center", 2),  # type: ignore[arg-type]
        size=entry.vector("size", 2, positive=True),  # type: ignore[arg-type]
        yaw=entry.number("yaw", 0.0),
        color=entry.vector("color", 3, TILE_COLOR, unit_range=True),  # type: ignore[arg-type]
    )


def _entries(top: _Entry, section: str, keys: Sequence[str]) -> List[_Entry]:
    items = top.raw(section, required=False)
    if items is None:
        return []
    if not isinstance(items, list):
        top.fail(section, f"must be a list, got {_describe(items)}")
    return [_Entry(top.source, f"{section}[{i}]", item, keys) for i, item in enumerate(items)]


def parse_world(data: Any, source: str = "<memory>") -> World:
    """Validate the parsed YAML ``data`` of a world file and build a :class:`World`.

    ``source`` names the file in error messages.
    """
    top = _Entry(source, "top level", data, _TOP_KEYS)
    name = top.identifier("name")
    if not NAME_PATTERN.match(name):
        top.fail("name", f"must match [a-z0-9_]+, got {name!r}")
    robot = _Entry(source, "robot", top.raw("robot", required=True), ("pose",))
    x, y, yaw = robot.vector("pose", 3)
    walls = tuple(_parse_wall(e) for e in _entries(top, "walls", _WALL_KEYS))
    obstacle_entries = _entries(top, "obstacles", _SOLID_KEYS)
    object_entries = _entries(top, "objects", _SOLID_KEYS + ("kind",))
    obstacles = tuple(_parse_solid(e, None) for e in obstacle_entries)
    objects = tuple(_parse_solid(e, e.choice("kind", ("red", "green"))) for e in object_entries)
    tiles = tuple(_parse_tile(e) for e in _entries(top, "tiles", _TILE_KEYS))
    seen: Dict[str, str] = {}
    for entry, solid in zip(obstacle_entries + object_entries, obstacles + objects):
        if solid.id in seen:
            entry.fail("id", f"duplicate id '{solid.id}' (first used by {seen[solid.id]})")
        seen[solid.id] = entry.where
    return World(name, Pose2D(x, y, yaw), walls, obstacles, objects, tiles, source)


def load_world(path: os.PathLike | str) -> World:
    """Read and validate the world file at ``path``."""
    source = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as err:
        raise WorldError(f"{source}: cannot read world file: {err.strerror or err}") from err
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as err:
        raise WorldError(f"{source}: not valid YAML: {err}") from err
    return parse_world(data, source)


# --------------------------------------------------------------------------- name resolution


def world_search_dirs() -> List[Path]:
    """Folders searched for a world given by bare name, in order.

    ``$MINITASK5_WORLD_PATH`` (colon-separated), the source tree's ``worlds/``,
    then the install space's ``share/minitask5/worlds``.
    """
    dirs = [Path(p) for p in os.environ.get(WORLD_PATH_ENV, "").split(os.pathsep) if p]
    here = Path(__file__).resolve()
    dirs.append(here.parents[2] / "worlds")  # <repo>/src/minitask5/world.py
    if len(here.parents) > 4:  # <prefix>/lib/python3/dist-packages/minitask5/world.py
        dirs.append(here.parents[4] / "share" / "minitask5" / "worlds")
    return dirs


def resolve_world_path(name_or_path: str, search_dirs: Optional[Sequence[Path]] = None) -> Path:
    """The file of a world given by bare name (``comp4034_training``) or by path."""
    candidate = Path(os.path.expanduser(name_or_path))
    if candidate.is_file():
        return candidate
    if NAME_PATTERN.match(name_or_path):
        dirs = list(search_dirs) if search_dirs is not None else world_search_dirs()
        for folder in dirs:
            for suffix in (".yaml", ".yml"):
                path = folder / f"{name_or_path}{suffix}"
                if path.is_file():
                    return path
        names = sorted(available_worlds(dirs))
        raise WorldError(f"{name_or_path}: no such world (known: {', '.join(names) or 'none'}; "
                         f"searched {', '.join(str(d) for d in dirs)})")
    raise WorldError(f"{name_or_path}: no such world file")


def available_worlds(search_dirs: Optional[Sequence[Path]] = None) -> Dict[str, Path]:
    """Bare world names found in ``search_dirs`` (first folder wins), mapped to their files."""
    found: Dict[str, Path] = {}
    for folder in search_dirs if search_dirs is not None else world_search_dirs():
        if folder.is_dir():
            for path in sorted(folder.glob("*.y*ml")):
                found.setdefault(path.stem, path)
    return found


def open_world(name_or_path: str) -> World:
    """Resolve and load a world given by bare name or path."""
    return load_world(resolve_world_path(name_or_path))


def describe(world: World) -> Mapping[str, Any]:
    """A short summary of ``world`` for logs: counts and extent."""
    xmin, ymin, xmax, ymax = world.bounds()
    return {
        "name": world.name,
        "walls": len(world.walls),
        "obstacles": len(world.obstacles),
        "objects": {k: sum(1 for o in world.objects if o.kind == k) for k in ("red", "green")},
        "tiles": len(world.tiles),
        "extent_m": [round(xmax - xmin, 2), round(ymax - ymin, 2)],
    }
