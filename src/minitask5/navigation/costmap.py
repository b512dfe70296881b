"""A layered costmap in the style of costmap_2d: static map, live obstacles, keepout, inflation.

Values follow costmap_2d: 0 free, 1..252 inflated (cost decays with distance from the nearest
obstacle), 253 inscribed (the robot's centre may not be here), 254 lethal, 255 unknown.
Keepout cells (blue tiles) are lethal, and the centre keeps ``tile_clearance`` off them (half the
body's width plus 0.05 m: passing straight by, the footprint stays off) as a hard limit; beyond it
the cost decays from the dearest passable (252) as an obstacle's does beyond the inscribed radius: a
tile is inflated like an obstacle whose inscribed radius is ``tile_clearance``. So a plan through a
strip between a tile and a wall keeps to its middle (a flat dearest band out to the swept radius left
the wall's side as the strip's only cheaper cells, and plans hugged the wall a couple of centimetres
off the body, where laser noise then hid every turn away from it). On cells the robot's centre has
driven over, the hard limit yields further, down to half the body's width plus 0.02 m
(minitask5.driven): where it drove in, it can drive out. Distances in metres, positions in the
costmap's frame.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import List, NamedTuple, Optional, Tuple

import cv2
import numpy as np

from minitask5.driven import DRIVEN_TILE_CLEARANCE, TILE_CLEARANCE, driven_mask
from minitask5.common.gridgeom import GridGeometry, ray_cells, resample_nearest
from minitask5.robot import INSCRIBED_RADIUS

FREE, INSCRIBED, LETHAL, NO_INFORMATION = 0, 253, 254, 255
BAND_COST = 252  # a tile's hard limit where it yields on a driven cell: the dearest passable
TRAP_RADIUS = 0.15  # m: a spot the robot got stuck in is closed this far round (more than a narrow band's width)


class _TileInflation(NamedTuple):
    """What the keepout layer's cost takes from the tiles alone (grids on the costmap's geometry)."""

    mask: np.ndarray  # the forbidden cells it was worked out from
    cost: np.ndarray  # uint8 inflated cost, before the hard limit yields on driven cells
    band: np.ndarray  # within the hard limit (inscribed or more)
    beyond_driven_clearance: np.ndarray  # within the hard limit (tile_clearance) but beyond DRIVEN_TILE_CLEARANCE


@dataclass(frozen=True)
class CostmapConfig:
    """Radii (m) and thresholds of the costmap."""

    robot_radius: float = INSCRIBED_RADIUS  # m: the centre never comes closer than this to an obstacle's edge
    inflation_radius: float = 0.55  # m: beyond this an obstacle adds no cost
    cost_scaling_factor: float = 8.0  # 1/m: how fast inflated cost decays (costmap_2d's formula)
    tile_clearance: float = TILE_CLEARANCE  # m: the centre never comes nearer a tile (except where it drove)
    lethal_threshold: int = 65  # map occupancy (0..100) at or above which a cell is an obstacle
    obstacle_range: float = 2.5  # m: laser hits nearer than this mark obstacles
    raytrace_range: float = 3.0  # m: beams clear marks up to this range


class Costmap:
    """Holds the layers and combines them into costs on the static map's geometry."""

    def __init__(self, config: CostmapConfig = CostmapConfig()):
        self.config = config
        self.geometry: Optional[GridGeometry] = None
        self.static: Optional[np.ndarray] = None  # int8 occupancy of the map topic
        self.obstacles: Optional[np.ndarray] = None  # bool marks from the laser
        self._keepout: Optional[np.ndarray] = None
        self._keepout_geometry: Optional[GridGeometry] = None
        self._cost: Optional[np.ndarray] = None
        self._cost_untrapped: Optional[np.ndarray] = None
        self._keepout_mask: Optional[np.ndarray] = None
        self._keepout_centres: Tuple[Optional[np.ndarray], np.ndarray] = (None, np.zeros((0, 2)))  # (of mask, N x 2)
        self._tile_band: Optional[np.ndarray] = None  # cells within a tile's hard limit (or the tile itself)
        self.traps: List[Tuple[float, float, float]] = []  # (x m, y m, until s): spots closed to plans for a while
        self.driven: List[Tuple[float, float]] = []  # positions (m) of the robot's centre, one per cell entered
        self._driven_cells: set = set()
        self._driven_grid: Optional[np.ndarray] = None  # driven_mask of self.driven on self.geometry, kept up
        self._tile_inflation: Optional[_TileInflation] = None  # of the latest keepout mask

    # ----------------------------------------------------------------- layers

    def set_static(self, data: np.ndarray, geometry: GridGeometry) -> None:
        """Take a new static map (int8 occupancy, -1 unknown); laser marks move onto its geometry."""
        if self.obstacles is not None and self.geometry is not None and not self.geometry.same_as(geometry):
            self.obstacles = resample_nearest(self.obstacles, self.geometry, geometry, fill=False)
        elif self.obstacles is None or self.geometry is None:
            self.obstacles = np.zeros(geometry.shape, dtype=bool)
        if self.geometry is None or not self.geometry.same_as(geometry):
            self._driven_cells = {geometry.cell_of(x, y) for x, y in self.driven}
            self._driven_grid = driven_mask(geometry, self.driven)
        self.geometry = geometry
        self.static = np.asarray(data, dtype=np.int8).reshape(geometry.shape)
        self._cost = None
        self._keepout_mask = None

    def set_keepout(self, data: np.ndarray, geometry: GridGeometry) -> None:
        """Take a keepout grid (cells of 100 are forbidden) on its own geometry."""
        self._keepout = np.asarray(data, dtype=np.int8).reshape(geometry.shape)
        self._keepout_geometry = geometry
        self._cost = None
        self._keepout_mask = None

    def add_trap(self, x: float, y: float, until: float) -> None:
        """Close the spot (x, y) (costmap frame, m) to plans until sim time ``until`` (s): cells within
        TRAP_RADIUS cost as much as inscribed space (a robot standing there may still plan its way out, and a
        plan that has no other way goes through it: see ``costs``)."""
        self.traps.append((x, y, until))
        self._cost = None

    def add_driven(self, x: float, y: float) -> None:
        """The robot's centre is at (x, y) (m): that cell stays open beside tiles from now on."""
        if self.geometry is None:
            return
        cell = self.geometry.cell_of(x, y)
        if cell not in self._driven_cells:
            self._driven_cells.add(cell)
            self.driven.append((x, y))
            if self._driven_grid is not None and self.geometry.inside(np.array(cell[0]), np.array(cell[1])):
                row, col = cell  # driven_mask grows each cell by one: its 3 x 3 block
                self._driven_grid[max(0, row - 1):row + 2, max(0, col - 1):col + 2] = True
            if self._keepout is not None:
                self._cost = None

    def expire_traps(self, now: float) -> None:
        """Reopen the spots whose time is over."""
        kept = [trap for trap in self.traps if trap[2] > now]
        if len(kept) != len(self.traps):
            self.traps, self._cost = kept, None

    def keepout_mask(self) -> np.ndarray:
        """Forbidden cells on the costmap's geometry (cached until the map or the keepout changes)."""
        assert self.geometry is not None
        if self._keepout_mask is None:
            if self._keepout is None or self._keepout_geometry is None:
                self._keepout_mask = np.zeros(self.geometry.shape, dtype=bool)
            else:
                resampled = resample_nearest(self._keepout, self._keepout_geometry, self.geometry, fill=0)
                self._keepout_mask = resampled >= 100
        return self._keepout_mask

    def keepout_centres(self) -> np.ndarray:
        """Centres (N, 2) m of the forbidden cells, worked out again only when :meth:`keepout_mask` is."""
        assert self.geometry is not None
        mask = self.keepout_mask()
        if self._keepout_centres[0] is not mask:
            rows, cols = np.nonzero(mask)
            self._keepout_centres = (mask, self.geometry.centers_of(rows, cols).reshape(-1, 2))
        return self._keepout_centres[1]

    def update_scan(self, origin: np.ndarray, hits: np.ndarray, no_return_ends: np.ndarray) -> None:
        """Clear marks along every beam from ``origin`` (2,), then mark ``hits`` (N, 2) within range.

        ``no_return_ends`` (M, 2) are the ends of beams that saw nothing (cleared to raytrace range).
        """
        if self.geometry is None or self.obstacles is None:
            return
        cfg = self.config
        hits = np.asarray(hits, dtype=float).reshape(-1, 2)
        distances = np.linalg.norm(hits - origin, axis=1)
        clear_ends = np.concatenate([
            np.where((distances <= cfg.raytrace_range)[:, None], hits,
                     origin + (hits - origin) * (cfg.raytrace_range / np.maximum(distances, 1e-9))[:, None]),
            np.asarray(no_return_ends, dtype=float).reshape(-1, 2)])
        rows, cols = ray_cells(self.geometry, origin, clear_ends)
        self.obstacles[rows, cols] = False
        near = hits[distances <= cfg.obstacle_range]
        rows, cols = self.geometry.cells_of(near)
        inside = self.geometry.inside(rows, cols)
        self.obstacles[rows[inside], cols[inside]] = True
        self._cost = None

    def clear_obstacles(self, center: Optional[np.ndarray] = None, keep_radius: float = 0.0) -> None:
        """Forget laser marks (all, or only those farther than ``keep_radius`` m from ``center``)."""
        if self.obstacles is None or self.geometry is None:
            return
        if center is None or keep_radius <= 0:
            self.obstacles[:] = False
        else:
            rows, cols = np.nonzero(self.obstacles)
            far = np.linalg.norm(self.geometry.centers_of(rows, cols) - center, axis=1) > keep_radius
            self.obstacles[rows[far], cols[far]] = False
        self._cost = None

    # ----------------------------------------------------------------- combined costs

    def costs(self, traps: bool = True) -> np.ndarray:
        """The combined uint8 cost grid (cached until a layer changes), with the trapped spots closed or
        (``traps`` False) without them: a trap is a way to avoid, never a wall round the robot."""
        if self._cost is None:
            self._cost_untrapped = self._combine()
            self._cost = self._cost_untrapped.copy() if self.traps else self._cost_untrapped
            for x, y, _ in self.traps:
                self._close_disc(self._cost, x, y, TRAP_RADIUS)
        assert self._cost_untrapped is not None
        return self._cost if traps else self._cost_untrapped

    def _combine(self) -> np.ndarray:
        assert self.static is not None and self.obstacles is not None and self.geometry is not None
        cfg = self.config
        lethal = (self.static >= cfg.lethal_threshold) | self.obstacles
        keepout = self.keepout_mask()
        self._tile_band = np.zeros(self.geometry.shape, dtype=bool)
        cost = np.zeros(self.geometry.shape, dtype=np.uint8)
        cost[self.static < 0] = NO_INFORMATION
        for mask, radius in ((lethal, cfg.robot_radius), (keepout, cfg.tile_clearance)):
            if not mask.any():
                continue
            if mask is keepout:
                inflated = self._tiles_inflated(keepout)
            else:
                inflated = self._inflated(mask, radius, to_edge=True)[1].astype(np.uint8)
            known = cost != NO_INFORMATION
            cost = np.where(known, np.maximum(cost, inflated), np.where(inflated >= INSCRIBED, inflated, cost))
            cost[mask] = LETHAL
        return cost.astype(np.uint8)

    def _inflated(self, mask: np.ndarray, radius: float, to_edge: bool) -> Tuple[np.ndarray, np.ndarray]:
        """(distance m, cost as float) of every cell from ``mask``'s cells: inscribed within ``radius``, then
        decaying to 0 beyond the inflation radius (widened by what ``radius`` exceeds the robot's)."""
        assert self.geometry is not None
        cfg, res = self.config, self.geometry.resolution
        distance = _metres(cv2.distanceTransform((~mask).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE),
                           res, to_edge)
        inflated = np.where(distance <= radius, INSCRIBED,
                            252.0 * np.exp(-cfg.cost_scaling_factor * (distance - radius)))
        inflated[distance > cfg.inflation_radius + (radius - cfg.robot_radius)] = 0
        return distance, inflated

    def _tiles_inflated(self, keepout: np.ndarray) -> np.ndarray:
        """The keepout layer's uint8 cost, its hard limit yielding on driven cells (sets ``_tile_band``). What
        depends on the tiles alone is kept until they change; the driven cells change as the robot moves."""
        cached, yielding = self._tile_layer(keepout)
        inflated = cached.cost.copy()
        inflated[yielding] = BAND_COST
        self._tile_band = cached.band & ~yielding
        return inflated

    def _tile_layer(self, keepout: np.ndarray) -> Tuple[_TileInflation, np.ndarray]:
        """The tiles' cached inflation (worked out again when ``keepout`` changed) and the cells where its hard
        limit yields (driven cells beyond DRIVEN_TILE_CLEARANCE)."""
        assert self.geometry is not None
        cached = self._tile_inflation
        if cached is None or cached.mask.shape != keepout.shape or not np.array_equal(cached.mask, keepout):
            radius = self.config.tile_clearance
            distance, inflated = self._inflated(keepout, radius, to_edge=False)
            cached = self._tile_inflation = _TileInflation(
                keepout.copy(), inflated.astype(np.uint8), inflated >= INSCRIBED,
                (distance <= radius) & (distance > DRIVEN_TILE_CLEARANCE))
        if self._driven_grid is None or self._driven_grid.shape != keepout.shape:
            self._driven_grid = driven_mask(self.geometry, self.driven)
        # clear_of_tiles within the hard limit (whose radius is the clearance): beyond the driven one on a driven cell
        return cached, self._driven_grid & cached.beyond_driven_clearance

    def closed_at(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """Per cell (index arrays inside the grid): whether ``costs(traps=False)`` is inscribed or more there,
        unknown cells aside (255 is no block). Read from the combined grid while it is up to date, else from the
        layers at these cells alone: the navigator asks this along its plan after every scan, and combining the
        whole grid each time cost more than the rest of its cycle."""
        if self._cost is not None:
            assert self._cost_untrapped is not None
            cost = self._cost_untrapped[rows, cols]
            return (cost >= INSCRIBED) & (cost != NO_INFORMATION)
        assert self.static is not None and self.obstacles is not None and self.geometry is not None
        lethal = (self.static >= self.config.lethal_threshold) | self.obstacles
        keepout = self.keepout_mask()
        closed = lethal[rows, cols] | keepout[rows, cols]
        if lethal.any():
            closed |= self._within_inscribed(lethal, rows, cols)
        if keepout.any():
            cached, yielding = self._tile_layer(keepout)
            closed |= cached.band[rows, cols] & ~yielding[rows, cols]
        return closed

    def _within_inscribed(self, lethal: np.ndarray, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """Whether each cell lies within the robot's radius of a ``lethal`` cell's edge, exactly as
        :meth:`_inflated` finds it (cv2's precise L2 distance is the float32 root of the squared cell distance, and
        the arithmetic after it float32 too), from the lethal cells in a window round each."""
        assert self.geometry is not None
        res, radius = self.geometry.resolution, self.config.robot_radius
        if rows.size == 0:
            return np.zeros(0, dtype=bool)
        reach = int(np.ceil((radius + res) / res)) + 1  # cells: beyond this no edge is within the radius
        offsets = np.arange(-reach, reach + 1)
        near_rows = rows[:, None, None] + offsets[None, :, None]  # (N, K, 1)
        near_cols = cols[:, None, None] + offsets[None, None, :]  # (N, 1, K)
        height, width = lethal.shape
        inside = (near_rows >= 0) & (near_rows < height) & (near_cols >= 0) & (near_cols < width)
        hit = inside & lethal[np.clip(near_rows, 0, height - 1), np.clip(near_cols, 0, width - 1)]
        none = np.iinfo(np.int64).max
        squared = offsets[:, None] ** 2 + offsets[None, :] ** 2  # (K, K) cells^2
        nearest = np.where(hit, squared[None, :, :], none).reshape(rows.size, -1).min(axis=1)
        found = nearest < none
        distance = _metres(np.sqrt(np.where(found, nearest, 0).astype(np.float32)), res, to_edge=True)
        return found & (distance <= radius)

    def narrowed(self, rows: np.ndarray, cols: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
        """(hard, narrow) per cell (index arrays inside the grid): ``hard`` cells are closed for good (an
        obstacle, a tile or its hard limit, a trapped spot); ``narrow`` ones only by an obstacle's inscribed
        radius, which a laser mark one cell nearer (noise across a cell edge) opens and closes from scan to
        scan at a passage as wide as the robot needs."""
        cost, untrapped = self.costs(), self.costs(traps=False)
        assert self._tile_band is not None
        values, tile = cost[rows, cols], self._tile_band[rows, cols]
        narrow = (untrapped[rows, cols] == INSCRIBED) & (values == INSCRIBED) & ~tile
        hard = ((values == LETHAL) | (values == INSCRIBED)) & ~narrow  # a tile's band is never below inscribed
        return hard, narrow

    def _close_disc(self, cost: np.ndarray, x: float, y: float, radius: float) -> None:
        """Raise the cells whose centres lie within ``radius`` (m) of (x, y) to inscribed cost, in place."""
        assert self.geometry is not None
        geometry = self.geometry
        row, col = geometry.cell_of(x, y)
        reach = int(np.ceil(radius / geometry.resolution)) + 1
        r0, r1 = max(0, row - reach), min(geometry.height, row + reach + 1)
        c0, c1 = max(0, col - reach), min(geometry.width, col + reach + 1)
        if r0 >= r1 or c0 >= c1:
            return
        rows, cols = np.mgrid[r0:r1, c0:c1]
        centres = geometry.centers_of(rows.ravel(), cols.ravel())
        near = (np.hypot(centres[:, 0] - x, centres[:, 1] - y) <= radius).reshape(rows.shape)
        window = cost[r0:r1, c0:c1]
        window[near & (window < INSCRIBED)] = INSCRIBED

    def as_occupancy(self) -> np.ndarray:
        """Costs as nav_msgs/OccupancyGrid values for RViz: 0..98 inflated, 99 inscribed, 100 lethal, -1 unknown."""
        cost = self.costs().astype(np.int16)
        out = np.round(cost * 98.0 / 252.0).astype(np.int16)
        out[cost == INSCRIBED] = 99
        out[cost == LETHAL] = 100
        out[cost == NO_INFORMATION] = -1
        return out.astype(np.int8)


def _metres(cells: np.ndarray, resolution: float, to_edge: bool) -> np.ndarray:
    """Distances in cells (float32, cv2's precise L2: centre to centre) as metres to the nearest cell's edge
    (``to_edge``) or centre, in float32 as the inflation's thresholds take them. To an obstacle cell's edge; to a
    tile cell's centre, since the tile layer marks every cell a tile point fell in and so is wider than the tile
    by half a cell on average."""
    return np.maximum(cells * resolution - (resolution / 2.0 if to_edge else 0.0), 0.0)
