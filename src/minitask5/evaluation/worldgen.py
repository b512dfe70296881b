"""Seeded random worlds in the shared world format: rooms, doors, targets, tiles and distractors.

A world is a rectangular arena cut into a grid of rooms by inner walls, each with a door, sometimes
with a corridor along one side that the rooms open onto; red
hydrants and green boxes are the targets; blue tiles lie on the floor; distractors are a brick
wall (red-ish, less saturated), a blue box that stands up (a postbox, not a tile) and neutral
obstacles. Placement is rejected and redrawn until every target can be reached and seen from a
stopping pose (the oracle's test) with tiles kept out, and nothing overlaps. Same seed, same world.

The ``hard`` style is for judging the explorer, not for passing: doors 0.5-0.9 m wide, tiles beside
door jambs and in the corridor leaving 0.45-0.6 m to pass, objects tucked into room corners (seen
only from inside), and solvability checked with the body alone (half the waffle's width plus
0.05 m), never with the explorer's own clearances.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, List, Optional, Tuple

import numpy as np
import yaml

from minitask5.evaluation.oracle import OracleConfig, oracle_tour_length
from minitask5.common.files import write_atomic
from minitask5.robot import WAFFLE
from minitask5.world import World, parse_world

WALL_COLORS = ((0.8, 0.8, 0.78), (0.6, 0.45, 0.3), (0.6, 0.6, 0.6))
BRICK = (0.55, 0.27, 0.2)
WALL_THICKNESS = 0.15  # m
TILE_WALL_SPACE = 0.02  # m of floor between a tile laid against a wall and the wall's face
DOOR_WIDTH = 1.0  # m
BODY_CHECK_RADIUS = WAFFLE.width / 2.0 + 0.05  # m: a hard world is solvable for the body plus 5 cm


@dataclass(frozen=True)
class WorldGenConfig:
    """Ranges of the arena (m), room grid and counts of things to place."""

    width: Tuple[float, float] = (7.0, 10.0)  # m, along x
    depth: Tuple[float, float] = (6.0, 9.0)  # m, along y
    room_columns: Tuple[int, int] = (2, 3)
    room_rows: Tuple[int, int] = (1, 2)  # counting a corridor as a row
    corridor_chance: float = 0.5  # with two rows or more, the first is a corridor across the arena
    corridor_width: float = 1.6  # m
    reds: Tuple[int, int] = (1, 3)
    greens: Tuple[int, int] = (1, 3)
    tiles: Tuple[int, int] = (2, 4)
    door_tiles: Tuple[int, int] = (0, 0)  # tiles laid just inside a door, beside one jamb (a passage beside a tile)
    door_tile_gap: Tuple[float, float] = (0.5, 0.6)  # m of floor they leave between their edge and the other jamb
    door_width: Tuple[float, float] = (DOOR_WIDTH, DOOR_WIDTH)  # m
    corridor_tiles: Tuple[int, int] = (0, 0)  # tiles in the corridor, leaving door_tile_gap to its north wall
    corner_objects: float = 0.0  # share of the targets put in a room corner, 0.1 m off both walls
    solvable_radius: float = 0.27  # m: the body radius the oracle's reachability check uses
    obstacles: Tuple[int, int] = (1, 3)
    clearance: float = 0.55  # m kept between placed things (and from walls and doors)
    attempts: int = 200  # placements tried before giving up on a layout


# named generator settings: ``evaluate --random-style NAME`` (worlds are named NAME_SEED, generated_SEED by default)
STYLES: Dict[str, WorldGenConfig] = {
    "default": WorldGenConfig(),
    "passages": WorldGenConfig(door_tiles=(1, 2)),  # one or two doors with a tile beside a jamb
    "hard": WorldGenConfig(room_rows=(2, 3), corridor_chance=0.8, door_tiles=(1, 3), door_tile_gap=(0.45, 0.6),
                           door_width=(0.5, 0.9), corridor_tiles=(1, 2), corner_objects=0.5,
                           solvable_radius=BODY_CHECK_RADIUS),
}


def style_world_name(style: str, seed: int) -> str:
    return f"generated_{seed}" if style == "default" else f"{style}_{seed}"


def _between(rng: np.random.Generator, bounds: Tuple[float, float]) -> float:
    return float(rng.uniform(bounds[0], bounds[1]))


def _count(rng: np.random.Generator, bounds: Tuple[int, int]) -> int:
    return int(rng.integers(bounds[0], bounds[1] + 1))


Door = Tuple[float, float, bool, float]  # centre (m), whether the wall runs along y (a wall across x), width (m)


def _walls(rng: np.random.Generator, width: float, x_splits: List[float], y_splits: List[float],
           corridor: bool, door_width: Tuple[float, float] = (DOOR_WIDTH, DOOR_WIDTH)
           ) -> Tuple[List[Dict[str, Any]], List[Door]]:
    """The outer walls and inner walls with one door per room side; returns the walls and the doors.

    ``x_splits`` and ``y_splits`` are the room boundaries including the outer ones; with ``corridor``
    the first row is one corridor across the whole width (no walls across it).
    """
    color = list(WALL_COLORS[int(rng.integers(len(WALL_COLORS)))])
    depth = y_splits[-1]
    walls = [
        {"center": [width / 2, 0.0], "size": [width + WALL_THICKNESS, WALL_THICKNESS], "color": color},
        {"center": [width / 2, depth], "size": [width + WALL_THICKNESS, WALL_THICKNESS], "color": color},
        {"center": [0.0, depth / 2], "size": [depth, WALL_THICKNESS], "yaw": math.pi / 2, "color": color},
        {"center": [width, depth / 2], "size": [depth, WALL_THICKNESS], "yaw": math.pi / 2, "color": color},
    ]
    doors: List[Door] = []

    def wall_with_door(fixed: float, low: float, high: float, across_x: bool) -> None:
        # a fixed width draws nothing, so that default worlds stay the ones earlier tables were made on
        opening = door_width[0] if door_width[0] == door_width[1] else _between(rng, door_width)
        door = float(rng.uniform(low + 0.4 + opening / 2, high - 0.4 - opening / 2))
        doors.append((fixed, door, True, opening) if across_x else (door, fixed, False, opening))
        for a, b in ((low, door - opening / 2), (door + opening / 2, high)):
            if b - a > 0.05:
                middle = (a + b) / 2
                walls.append({"center": [fixed, middle] if across_x else [middle, fixed],
                              "size": [b - a, WALL_THICKNESS], "yaw": math.pi / 2 if across_x else 0.0,
                              "color": color})

    for x in x_splits[1:-1]:  # walls across x, a door into each room row (none across the corridor)
        for j in range(1 if corridor else 0, len(y_splits) - 1):
            wall_with_door(x, y_splits[j], y_splits[j + 1], across_x=True)
    for y in y_splits[1:-1]:  # walls across y, a door in each room column
        for i in range(len(x_splits) - 1):
            wall_with_door(y, x_splits[i], x_splits[i + 1], across_x=False)
    for wall in walls:
        wall.setdefault("yaw", 0.0)
        wall["height"] = 2.5
    return walls, doors


class _Placer:
    """Free spots in the arena, away from walls, doors and what was placed before."""

    def __init__(self, rng: np.random.Generator, x_splits: List[float], y_splits: List[float],
                 doors: List[Door], clearance: float):
        self.rng, self.width, self.depth = rng, x_splits[-1], y_splits[-1]
        self.x_walls, self.y_walls = x_splits[1:-1], y_splits[1:-1]
        self.taken: List[Tuple[float, float, float]] = [(x, y, max(w, DOOR_WIDTH)) for x, y, _, w in doors]
        self.x_splits, self.y_splits = x_splits, y_splits
        self.clearance = clearance

    def spot(self, radius: float) -> Optional[Tuple[float, float]]:
        margin = radius + self.clearance
        for _ in range(100):
            x = float(self.rng.uniform(margin, self.width - margin))
            y = float(self.rng.uniform(margin, self.depth - margin))
            if self._near_inner_wall(x, y, margin):
                continue
            if all(math.hypot(x - tx, y - ty) > radius + r + self.clearance for tx, ty, r in self.taken):
                self.taken.append((x, y, radius))
                return x, y
        return None

    def corner(self, radius: float) -> Optional[Tuple[float, float]]:
        """A spot in a random room corner, its edge 0.1 m off both walls (None when all tried are taken)."""
        inset = WALL_THICKNESS / 2 + 0.1 + radius
        for _ in range(20):
            i, j = int(self.rng.integers(len(self.x_splits) - 1)), int(self.rng.integers(len(self.y_splits) - 1))
            x = self.x_splits[i] + inset if self.rng.random() < 0.5 else self.x_splits[i + 1] - inset
            y = self.y_splits[j] + inset if self.rng.random() < 0.5 else self.y_splits[j + 1] - inset
            if all(math.hypot(x - tx, y - ty) > radius + r + self.clearance for tx, ty, r in self.taken):
                self.taken.append((x, y, radius))
                return x, y
        return None

    def _near_inner_wall(self, x: float, y: float, margin: float) -> bool:
        return any(abs(x - wx) < margin for wx in self.x_walls) or any(abs(y - wy) < margin for wy in self.y_walls)


def _door_tiles(rng: np.random.Generator, doors: List[Door], count: int, gap: Tuple[float, float]
                ) -> List[Dict[str, Any]]:
    """Tiles just inside ``count`` doors, beside one jamb: the way through is the strip of ``gap`` m left
    between the tile's edge and the other jamb."""
    tiles: List[Dict[str, Any]] = []
    for index in rng.permutation(len(doors))[:count]:
        x, y, along_y, opening = doors[int(index)]
        side, jamb, width = float(rng.choice([-1.0, 1.0])), float(rng.choice([-1.0, 1.0])), _between(rng, gap)
        off_wall = side * (WALL_THICKNESS / 2 + 0.25 + TILE_WALL_SPACE)  # the tile's near edge off the wall's face
        along = jamb * (opening / 2 - width - 0.25)  # its edge ``width`` m in from the jamb on the ``jamb`` side
        centre = [x + off_wall, y + along] if along_y else [x + along, y + off_wall]
        tiles.append({"center": centre, "size": [0.5, 0.5], "yaw": 0.0})
    return tiles


def _corridor_tiles(rng: np.random.Generator, width: float, corridor_width: float, count: int,
                    gap: Tuple[float, float], placer: _Placer) -> List[Dict[str, Any]]:
    """Tiles against the corridor's south wall, leaving ``gap`` m of floor to its north wall: a strip to pass."""
    tiles: List[Dict[str, Any]] = []
    for _ in range(count):
        size = corridor_width - WALL_THICKNESS - TILE_WALL_SPACE - _between(rng, gap)  # across the corridor
        x = _between(rng, (0.8, width - 0.8))
        y = WALL_THICKNESS / 2 + TILE_WALL_SPACE + size / 2
        if all(abs(x - t["center"][0]) > 1.5 for t in tiles):
            tiles.append({"center": [x, y], "size": [0.5, round(size, 3)], "yaw": 0.0})
            placer.taken.append((x, y, size / 2))
    return tiles


def _layout(rng: np.random.Generator, name: str, config: WorldGenConfig) -> Optional[Dict[str, Any]]:
    width, x_splits, y_splits, corridor = _rooms(rng, config)
    walls, doors = _walls(rng, width, x_splits, y_splits, corridor, config.door_width)
    placer = _Placer(rng, x_splits, y_splits, doors, config.clearance)
    door_tiles = _door_tiles(rng, doors, _count(rng, config.door_tiles), config.door_tile_gap) \
        if config.door_tiles[1] > 0 else []
    spawn = placer.spot(0.35)
    if spawn is None:
        return None
    pose = [spawn[0], spawn[1], float(rng.uniform(-math.pi, math.pi))]
    data: Dict[str, Any] = {"name": name, "robot": {"pose": pose}, "walls": walls, "obstacles": [], "objects": [],
                            "tiles": door_tiles}
    if corridor:
        data["tiles"] += _corridor_tiles(rng, width, config.corridor_width, _count(rng, config.corridor_tiles),
                                         config.door_tile_gap, placer)
    if not _place_objects(rng, config, placer, data) or not _place_distractors(rng, config, placer, data):
        return None
    return data


def _rooms(rng: np.random.Generator, config: WorldGenConfig) -> Tuple[float, List[float], List[float], bool]:
    """The arena's width (m), the x and y of its room walls (m) and whether a corridor runs along the south wall
    (rooms above it)."""
    width, depth = round(_between(rng, config.width), 2), round(_between(rng, config.depth), 2)
    columns, rows = _count(rng, config.room_columns), _count(rng, config.room_rows)
    corridor = bool(rows > 1 and rng.random() < config.corridor_chance)
    x_splits = [width * i / columns for i in range(columns + 1)]
    if corridor:
        y_splits = [0.0] + [config.corridor_width + (depth - config.corridor_width) * j / (rows - 1)
                            for j in range(rows)]
    else:
        y_splits = [depth * j / rows for j in range(rows + 1)]
    return width, x_splits, y_splits, corridor


def _place_objects(rng: np.random.Generator, config: WorldGenConfig, placer: "_Placer",
                   data: Dict[str, Any]) -> bool:
    """Add the red hydrants, the green boxes and the tiles to ``data``; False when one finds no room."""
    def target_spot(radius: float) -> Optional[Tuple[float, float]]:
        if config.corner_objects > 0.0 and rng.random() < config.corner_objects:
            return placer.corner(radius)
        return placer.spot(radius)

    for i in range(_count(rng, config.reds)):
        at = target_spot(0.15)
        if at is None:
            return False
        data["objects"].append({"id": f"hydrant_{i}", "kind": "red", "shape": "cylinder", "center": list(at),
                                "radius": 0.15, "height": 0.7})
    for i in range(_count(rng, config.greens)):
        at = target_spot(0.36)
        if at is None:
            return False
        data["objects"].append({"id": f"green_box_{i}", "kind": "green", "shape": "box", "center": list(at),
                                "size": [0.5, 0.5], "yaw": float(rng.uniform(0, math.pi / 2)), "height": 1.0})
    for i in range(_count(rng, config.tiles)):
        at = placer.spot(0.36)
        if at is None:
            return False
        data["tiles"].append({"center": list(at), "size": [0.5, 0.5], "yaw": 0.0})
    return True


def _place_distractors(rng: np.random.Generator, config: WorldGenConfig, placer: "_Placer",
                       data: Dict[str, Any]) -> bool:
    """Add the postbox, the brick pillar and the crates to ``data``; False when one finds no room."""
    distractors = [("postbox", "box", (0.1, 0.2, 0.6), 0.45), ("brick_pillar", "box", BRICK, 0.4)]
    distractors += [(f"crate_{i}", "box" if rng.random() < 0.5 else "cylinder", (0.5, 0.5, 0.5), 0.3)
                    for i in range(_count(rng, config.obstacles))]
    for ident, shape, color, size in distractors:
        at = placer.spot(size / math.sqrt(2) + 0.05)
        if at is None:
            return False
        entry: Dict[str, Any] = {"id": ident, "shape": shape, "center": list(at), "height": 1.0, "color": list(color)}
        if shape == "box":
            entry.update(size=[size, size], yaw=float(rng.uniform(0, math.pi / 2)))
        else:
            entry["radius"] = size / 2
        data["obstacles"].append(entry)
    return True


def generate_world(seed: int, name: Optional[str] = None, config: WorldGenConfig = WorldGenConfig()
                   ) -> Tuple[World, Dict[str, Any]]:
    """A valid random world for ``seed`` (the World and its YAML data); raises RuntimeError if none is found."""
    rng = np.random.default_rng(seed)
    world_name = name or f"generated_{seed}"
    for _ in range(config.attempts):
        data = _layout(rng, world_name, config)
        if data is None:
            continue
        data = _rounded(data)
        world = parse_world(data, f"<generated world {seed}>")
        # every target reachable and visible (default: with the explorer's clearances; hard: the body's)
        if oracle_tour_length(world, OracleConfig(body_radius=config.solvable_radius)) is not None:
            return world, data
    raise RuntimeError(f"no valid world for seed {seed} in {config.attempts} attempts")


def _rounded(data: Any) -> Any:
    """Floats to millimetres, so that world files stay readable."""
    if isinstance(data, float):
        return round(data, 3)
    if isinstance(data, list):
        return [_rounded(v) for v in data]
    if isinstance(data, dict):
        return {k: _rounded(v) for k, v in data.items()}
    return data


def write_world(data: Dict[str, Any], path: Path) -> Path:
    """Write a world's YAML data (as :func:`generate_world` returns it) atomically."""
    header = f"# Generated by minitask5.evaluation.worldgen ({data['name']}).\n"
    write_atomic(Path(path), (header + yaml.safe_dump(data, sort_keys=False, default_flow_style=None)).encode())
    return Path(path)
