"""A pinhole RGB camera rendered by column ray casting, with the floor projected per pixel.

The camera looks along the robot's heading with no tilt (the waffle's R200), so vertical
edges stay vertical: each image column is one horizontal ray; a solid hit at depth z (m,
along the optical axis) spans the rows between its top and its floor contact. Solids are
painted far to near, so nearer ones hide farther ones. Floor pixels are intersected with
the ground plane and coloured blue inside tiles. Colours are the world's linear RGB scaled
to 0-255, with Lambert-like shading by incidence angle, as Gazebo classic renders them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Tuple

import cv2
import numpy as np

from minitask5.robot import WAFFLE
from minitask5.sim import kernels
from minitask5.sim.raycast import ray_circle_distances, ray_segment_distances
from minitask5.sim.scene import Scene

MAX_LAYERS = 8  # nearest hits painted per column; farther ones are behind a tall one in practice
NEAR_PLANE = 0.02  # m: floor polygons are clipped at this depth before projection
VIEW_MARGIN = 1e-6  # rad: the view's wedge is widened by this when segments out of view are left out
DEPTH_MARGIN = 1e-6  # m: tiles behind the near plane by more than this are left out before clipping


def encode_jpeg(pixels: np.ndarray, quality: int) -> bytes:
    """An rgb8 image (H, W, 3) as the JPEG bytes a compressed camera sends (bgr8 inside, as image_transport's
    compressed publisher and raspicam_node write it), at ``quality`` (1-100)."""
    _, encoded = cv2.imencode(".jpg", cv2.cvtColor(pixels, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, quality])
    return encoded.tobytes()


def _turned(vector: np.ndarray, angle: float) -> np.ndarray:
    """A 2-D vector turned counterclockwise by ``angle`` (rad)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([vector[0] * c - vector[1] * s, vector[0] * s + vector[1] * c])


def _clip_near(polygon: np.ndarray, near: float) -> np.ndarray:
    """Clip a polygon of (depth, lateral) points to depth >= ``near`` (Sutherland-Hodgman, one plane)."""
    kept = []
    count = polygon.shape[0]
    for i in range(count):
        a, b = polygon[i], polygon[(i + 1) % count]
        a_in, b_in = a[0] >= near, b[0] >= near
        if a_in:
            kept.append(a)
        if a_in != b_in:
            t = (near - a[0]) / (b[0] - a[0])
            kept.append(a + t * (b - a))
    return np.array(kept).reshape(-1, 2)


@dataclass(frozen=True)
class CameraConfig:
    """Image size (px), horizontal field of view (rad), depth limit (m), looks and noise."""

    width: int = 640
    height: int = 480
    hfov: float = WAFFLE.camera_hfov
    max_depth: float = 30.0
    floor_color: Tuple[float, float, float] = (0.72, 0.72, 0.72)
    sky_color: Tuple[float, float, float] = (0.70, 0.70, 0.70)
    tile_color: Tuple[float, float, float] = (0.0, 0.0, 1.0)
    noise_std: float = 0.0  # per-pixel Gaussian noise, in 0-255 units
    lighting_variation: float = 0.0  # frame brightness varies uniformly within +-this fraction

    @property
    def fx(self) -> float:
        """Focal length in pixels (square pixels: fy = fx)."""
        return (self.width / 2.0) / math.tan(self.hfov / 2.0)

    @property
    def cx(self) -> float:
        return self.width / 2.0

    @property
    def cy(self) -> float:
        return self.height / 2.0


class Camera:
    """Renders rgb8 images of a :class:`Scene` from a camera pose in ``map``."""

    def __init__(self, scene: Scene, config: CameraConfig):
        self.config = config
        self.segments, seg_box = scene.segments(0.0)
        self.circles, circle_ids = scene.circles_taller_than(0.0)
        self.heights = np.concatenate([scene.box_heights[seg_box], scene.circle_heights[circle_ids]])
        self.colors = np.concatenate([scene.box_colors[seg_box], scene.circle_colors[circle_ids]]) * 255.0
        edges = self.segments[:, 1] - self.segments[:, 0]
        normals = np.stack([-edges[:, 1], edges[:, 0]], axis=1)
        self.segment_normals = normals / np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-12)
        self.tiles = scene.tile_corners
        cols = np.arange(config.width) + 0.5
        rows = np.arange(config.height) + 0.5
        self.col_slope = (cols - config.cx) / config.fx  # image x / depth, positive to the right
        self.col_cos = 1.0 / np.sqrt(1.0 + self.col_slope ** 2)  # depth = distance * col_cos
        self.rows = rows[:, None]
        below = rows > config.cy
        self.floor_rows = np.flatnonzero(below)
        self.floor_depth_per_height = config.fx / (rows[below] - config.cy)  # depth = this * camera height
        self._background_cache: Optional[Tuple[float, np.ndarray]] = None

    def render(self, x: float, y: float, z: float, yaw: float, rng: np.random.Generator) -> np.ndarray:
        """An (H, W, 3) uint8 RGB image from a camera at (x, y) m, ``z`` m above the floor, heading ``yaw``."""
        cfg = self.config
        forward = np.array([math.cos(yaw), math.sin(yaw)])
        right = np.array([math.sin(yaw), -math.cos(yaw)])
        image = self._background(z).copy()
        self._paint_tiles(image, np.array([x, y]), z, forward, right)
        self._paint_solids(image, np.array([x, y]), z, forward, right)
        brightness = 1.0
        if cfg.lighting_variation > 0:
            brightness += float(rng.uniform(-cfg.lighting_variation, cfg.lighting_variation))
        if cfg.noise_std > 0:
            noisy = image.astype(np.float32) * brightness
            noisy += rng.standard_normal(image.shape, dtype=np.float32) * np.float32(cfg.noise_std)
            return np.clip(noisy, 0, 255).astype(np.uint8)
        if brightness != 1.0:
            return cv2.convertScaleAbs(image, alpha=brightness)
        return image

    def _background(self, z: float) -> np.ndarray:
        """Sky above the horizon and the bare floor below it, darkening with depth (cached per height)."""
        if self._background_cache is not None and self._background_cache[0] == z:
            return self._background_cache[1]
        cfg = self.config
        image = np.empty((cfg.height, cfg.width, 3), dtype=np.uint8)
        image[:] = np.round(np.array(cfg.sky_color) * 255.0).astype(np.uint8)
        depth = self.floor_depth_per_height * z
        near = depth <= cfg.max_depth
        shade = 1.0 - 0.25 * np.clip(depth[near] / cfg.max_depth, 0.0, 1.0)
        floor = np.array(cfg.floor_color) * 255.0
        image[self.floor_rows[near]] = np.round(shade[:, None, None] * floor[None, None, :]).astype(np.uint8)
        self._background_cache = (z, image)
        return image

    def _paint_tiles(self, image: np.ndarray, origin: np.ndarray, z: float,
                     forward: np.ndarray, right: np.ndarray) -> None:
        """Fill each tile's perspective projection (clipped at the near plane) in the tile colour."""
        cfg = self.config
        color = tuple(float(c) * 255.0 * 0.95 for c in cfg.tile_color)
        # a tile wholly behind the near plane clips to nothing (tested with a margin: the loop's own products decide)
        ahead = ((self.tiles - origin) @ forward >= NEAR_PLANE - DEPTH_MARGIN).any(axis=1)
        for quad in self.tiles[ahead]:
            rel = quad - origin
            depth, lateral = rel @ forward, rel @ right
            polygon = _clip_near(np.stack([depth, lateral], axis=1), NEAR_PLANE)
            if polygon.shape[0] < 3:
                continue
            u = cfg.cx + cfg.fx * polygon[:, 1] / polygon[:, 0]
            v = cfg.cy + cfg.fx * z / polygon[:, 0]
            pixels = np.round(np.stack([u, v], axis=1) * 16.0 - 8.0).astype(np.int32)
            cv2.fillPoly(image, [pixels], color, lineType=cv2.LINE_8, shift=4)

    def _paint_solids(self, image: np.ndarray, origin: np.ndarray, z: float,
                      forward: np.ndarray, right: np.ndarray) -> None:
        """Paint every column's solids, nearest over farther, onto ``image`` from a camera at ``origin`` (m) and
        ``z`` m up, looking along ``forward`` (``right`` its right-hand side)."""
        directions = forward[None, :] + self.col_slope[:, None] * right[None, :]
        directions *= self.col_cos[:, None]
        hits = self._nearest_hits(origin, directions)
        if hits is None:
            return
        shapes, distances, depths = hits
        if kernels.COMPILED:
            cfg = self.config
            kernels.paint_columns(image, origin, directions, shapes, distances, depths, self.heights, self.colors,
                                  self.segment_normals, self.circles, z, cfg.cy, cfg.fx)
            return
        columns, layer_of_run, first_rows, last_rows = self._shown_runs(depths, self.heights[shapes], z)
        colors = self._shaded_colors(origin, directions[columns], distances[columns, layer_of_run],
                                     shapes[columns, layer_of_run])  # (runs, 3)
        self._paint_runs(image, columns, first_rows, last_rows, colors)

    def _nearest_hits(self, origin: np.ndarray, directions: np.ndarray
                      ) -> Optional[Tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """(shapes, distances, depths), each (W, L): per column ray, the nearest MAX_LAYERS shapes it hits (numbers:
        segments, then circles), nearest first, their distances (m) and depths along the optical axis (m, inf
        beyond max_depth; of equal depths, faces that meet or coincide, the shape listed first); None when there
        is nothing to hit."""
        in_view = self._segments_in_view(origin, directions[-1], directions[0])
        shapes = np.concatenate([in_view, self.segments.shape[0] + np.arange(self.circles.shape[0])])
        layers = min(MAX_LAYERS, shapes.size)
        if layers == 0:
            return None
        segments, max_depth = self.segments[in_view], self.config.max_depth
        circle_distances = ray_circle_distances(origin, directions, self.circles)
        if kernels.COMPILED:
            order, distances, depths = kernels.nearest_layers(origin, directions, self.col_cos, segments,
                                                              circle_distances, max_depth, layers)
            return shapes[order], distances, depths
        distance = np.concatenate([ray_segment_distances(origin, directions, segments), circle_distances], axis=1)
        depth = distance * self.col_cos[:, None]  # (W, P)
        depth[depth > max_depth] = np.inf
        order = np.argsort(depth, axis=1, kind="stable")[:, :layers]
        return (shapes[order], np.take_along_axis(distance, order, axis=1),
                np.take_along_axis(depth, order, axis=1))

    def _shown_runs(self, layer_depth: np.ndarray, heights: np.ndarray, z: float
                    ) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(columns, layers, first rows, last rows) of the runs of pixels each column shows of its nearest hits
        (``layer_depth`` (W, L) m, nearest first, of shapes ``heights`` (W, L) m tall, from a camera ``z`` m up)."""
        cfg = self.config
        tops = cfg.cy - cfg.fx * (heights - z) / layer_depth
        bottoms = cfg.cy + cfg.fx * z / layer_depth
        # Pixel centres (row + 0.5) within [top, bottom] are covered; as integer rows that is
        # ceil(top - 0.5) .. floor(bottom - 0.5).
        first_rows = np.clip(np.ceil(np.nan_to_num(tops, nan=np.inf) - 0.5), 0, cfg.height).astype(np.int32)
        last_rows = np.clip(np.floor(np.nan_to_num(bottoms, nan=-np.inf) - 0.5), -1, cfg.height - 1).astype(np.int32)
        drawn = np.isfinite(layer_depth) & (first_rows <= last_rows)
        # A nearer hit meets the floor lower in the image, so a hit shows only above the first row of every
        # nearer one (none behind one that reaches the top): each column's shown runs are disjoint
        firsts_drawn = np.where(drawn, first_rows, cfg.height)
        nearer_first = np.empty_like(firsts_drawn)
        nearer_first[:, 0] = cfg.height
        np.minimum.accumulate(firsts_drawn[:, :-1], axis=1, out=nearer_first[:, 1:])
        last_shown = np.minimum(last_rows, nearer_first - 1)
        shown = drawn & (first_rows <= last_shown)
        columns, layers = np.nonzero(shown)
        return columns, layers, first_rows[shown], last_shown[shown]

    def _paint_runs(self, image: np.ndarray, columns: np.ndarray, first_rows: np.ndarray, last_rows: np.ndarray,
                    colors: np.ndarray) -> None:
        """Paint disjoint vertical runs (a column's rows ``first_rows``..``last_rows``) in ``colors`` (N, 3)."""
        cfg = self.config
        rgb = np.clip(colors, 0, 255).astype(np.uint8)
        # A column's rows are numbered by a running sum of each run's start (+code) and end (-code), code =
        # 1 + the run's number (0: not painted)
        code = np.arange(1, columns.size + 1, dtype=np.int32)
        edges = np.zeros((cfg.width, cfg.height + 1), dtype=np.int32)  # a column per row: the sum runs along rows
        edges[columns, first_rows] = code
        edges[columns, last_rows + 1] -= code
        index = cv2.transpose(np.cumsum(edges, axis=1, dtype=np.int32)[:, :cfg.height])
        painted = (index > 0).view(np.uint8)
        # colours packed as one uint32 (RGB + a pad byte), which np.take gathers several times faster than
        # 3-byte rows
        lookup = np.zeros((columns.size + 1, 4), dtype=np.uint8)
        lookup[1:, :3] = rgb
        gathered = np.take(lookup.view(np.uint32).ravel(), index).view(np.uint8).reshape(cfg.height, cfg.width, 4)
        cv2.copyTo(cv2.cvtColor(gathered, cv2.COLOR_RGBA2RGB), painted, image)

    def _segments_in_view(self, origin: np.ndarray, right_ray: np.ndarray, left_ray: np.ndarray) -> np.ndarray:
        """Numbers (ascending) of the segments that meet the wedge between the rightmost and the leftmost column's
        rays (unit vectors; widened by a hair against rounding): no column's ray can hit the others. A segment meets
        the wedge if an end lies in it or it crosses one of its two edges."""
        right, left = _turned(right_ray, -VIEW_MARGIN), _turned(left_ray, VIEW_MARGIN)

        def inside(points: np.ndarray) -> np.ndarray:  # counterclockwise of the right edge, clockwise of the left
            rel = points - origin
            return (right[0] * rel[:, 1] - right[1] * rel[:, 0] >= 0.0) & \
                (rel[:, 0] * left[1] - rel[:, 1] * left[0] >= 0.0)
        crossing = np.isfinite(ray_segment_distances(origin, np.stack([right, left]), self.segments)).any(axis=0)
        return np.flatnonzero(inside(self.segments[:, 0]) | inside(self.segments[:, 1]) | crossing)

    def _shaded_colors(self, origin: np.ndarray, directions: np.ndarray, distances: np.ndarray,
                       hits: np.ndarray) -> np.ndarray:
        """Colour (N, 3) of ``hits`` (shape numbers: segments, then circles) ``distances`` (N,) m along ``directions``
        (N, 2) from ``origin``, shaded by the angle between ray and surface normal."""
        n_segments = self.segments.shape[0]
        is_segment = hits < n_segments
        normals = np.zeros((hits.size, 2))
        normals[is_segment] = self.segment_normals[hits[is_segment]]
        on_circle = ~is_segment
        if on_circle.any():
            points = origin[None, :] + directions[on_circle] * distances[on_circle, None]
            radial = points - self.circles[hits[on_circle] - n_segments, :2]
            radial /= np.maximum(np.linalg.norm(radial, axis=-1, keepdims=True), 1e-12)
            normals[on_circle] = radial
        incidence = np.abs(np.sum(normals * directions, axis=-1))
        shade = 0.45 + 0.55 * incidence
        return (self.colors[hits] * shade[:, None]).astype(np.float32)
