"""The simulator's and the navigator's compiled kernels (sim/kernels.py, gridgeom.ray_cells's, gridgraph's
wave) and the camera coverage's give the numpy (or scipy) code's arrays exactly: the nearest layers per column
ray, painted runs, first hits, marked beams, crossed cells, path costs, the coverage's cells and whole camera
images. Where numba is absent (the Noetic tier) the kernels' Python loops are checked on small cases; with
numba, the compiled ones on large cases and on images of the worlds."""
import math

import numpy as np
import pytest

from minitask5.common import gridgeom, gridgraph
from minitask5.mapping import coverage
from minitask5.sim import kernels
from minitask5.sim.camera import MAX_LAYERS, Camera, CameraConfig
from minitask5.sim.raycast import ray_circle_distances, ray_segment_distances
from minitask5.sim.scene import build_scene
from minitask5.evaluation.worldgen import generate_world
from minitask5.world import open_world

KERNELS = (kernels.nearest_layers, kernels.first_hits, kernels.paint_columns, kernels.mark_beams,
           gridgeom._mark_crossed, gridgraph._wave, coverage._walk_rays, coverage._count_rays)
needs_numba = pytest.mark.skipif(kernels.numba is None, reason="numba is not installed: only the kernels' Python "
                                 "loops are checked (apt install python3-numba)")


def python_loops(kernel):
    """The kernel as plain Python (numba keeps it as py_func)."""
    return getattr(kernel, "py_func", kernel)


def numpy_layers(origin, directions, col_cos, segments, circles, max_depth, layers):
    """The camera's numpy code for the nearest layers (camera._nearest_hits without numba)."""
    distance = np.concatenate([ray_segment_distances(origin, directions, segments),
                               ray_circle_distances(origin, directions, circles)], axis=1)
    depth = distance * col_cos[:, None]
    depth[depth > max_depth] = np.inf
    order = np.argsort(depth, axis=1, kind="stable")[:, :layers]
    return order, np.take_along_axis(distance, order, axis=1), np.take_along_axis(depth, order, axis=1)


def random_scene(rng, segment_count, circle_count, parallel_ray=True):
    """Segments (some sharing ends, some coinciding, some parallel to the rays, one of zero length) and circles
    round the origin; rays across a 1.085 rad view (with ``parallel_ray``, one of them turned along a segment:
    the rays are then out of order)."""
    segments = rng.uniform(-4.0, 4.0, (segment_count, 2, 2))
    segments[1::5, 0] = segments[0::5, 1][:segments[1::5].shape[0]]  # meeting ends
    segments[2::7] = segments[3::7][:segments[2::7].shape[0]]  # coinciding faces: equal depths
    segments[-1, 1] = segments[-1, 0]
    circles = np.column_stack([rng.uniform(-4.0, 4.0, (circle_count, 2)), rng.uniform(0.05, 0.5, circle_count)])
    origin = rng.uniform(-1.0, 1.0, 2)
    yaw = rng.uniform(-math.pi, math.pi)
    slope = np.linspace(-0.6, 0.6, 64 if segment_count < 40 else 640)
    cos = 1.0 / np.sqrt(1.0 + slope ** 2)
    forward, right = np.array([math.cos(yaw), math.sin(yaw)]), np.array([math.sin(yaw), -math.cos(yaw)])
    directions = (forward[None, :] + slope[:, None] * right[None, :]) * cos[:, None]
    if parallel_ray:
        directions[5] = (segments[4, 1] - segments[4, 0]) / max(np.linalg.norm(segments[4, 1] - segments[4, 0]),
                                                                1e-12)
    else:  # segments through the origin's line of sight, and one ending at a column's ray
        segments[6] = [origin + 0.5 * directions[10], origin + 3.0 * directions[10]]
        segments[7, 0] = origin + 2.0 * directions[20]
    return origin, directions, cos, segments, circles


def assert_layers_equal(kernel, seed, segment_count, circle_count, max_depth, layers):
    rng = np.random.default_rng(seed)
    origin, directions, cos, segments, circles = random_scene(rng, segment_count, circle_count, seed % 2 == 0)
    circle_distances = ray_circle_distances(origin, directions, circles)
    got = kernel(origin, directions, cos, segments, circle_distances, max_depth, layers)
    want = numpy_layers(origin, directions, cos, segments, circles, max_depth, layers)
    hit = np.isfinite(want[2])  # the layers left over say nothing but their depth, inf
    assert np.array_equal(np.isfinite(got[2]), hit), f"hits differ (seed {seed})"
    for name, a, b in zip(("order", "distances", "depths"), got, want):
        assert a.dtype == b.dtype and np.array_equal(a[hit], b[hit]), f"{name} differ (seed {seed})"
    return int(hit.sum())


@pytest.mark.parametrize("seed", range(6))
def test_the_nearest_layers_loops_order_hits_as_a_stable_sort(seed):
    assert_layers_equal(python_loops(kernels.nearest_layers), seed, 12, 2, 3.0 + seed, min(MAX_LAYERS, 3 + seed))


@needs_numba
@pytest.mark.parametrize("seed", range(20))
def test_compiled_nearest_layers_equal_the_numpy_code(seed):
    assert_layers_equal(kernels.nearest_layers, seed, 120, 6, 30.0 if seed % 2 else 4.0, MAX_LAYERS)


def world_named(name):
    return generate_world(3)[0] if name == "generated_3" else open_world(name)


@pytest.mark.parametrize("name, compiled", [(name, False) for name in ("comp4034_training", "generated_3")] +
                         [pytest.param(name, True, marks=needs_numba) for name in ("comp4034_training", "generated_3")])
def test_images_with_the_kernels_are_the_numpy_images_byte_for_byte(name, compiled, monkeypatch):
    """Full-size images with the compiled kernels; without numba, the kernels' loops on images of 32 x 24 px."""
    world = world_named(name)
    camera = Camera(build_scene(world), CameraConfig() if compiled else CameraConfig(width=32, height=24))
    monkeypatch.setattr(kernels, "COMPILED", True)
    if not compiled:
        for kernel in ("nearest_layers", "paint_columns"):
            monkeypatch.setattr(kernels, kernel, python_loops(getattr(kernels, kernel)))
    rng = np.random.default_rng(11)
    xmin, ymin, xmax, ymax = world.bounds(0.0)
    poses = [(rng.uniform(xmin, xmax), rng.uniform(ymin, ymax), rng.uniform(0.05, 0.4), rng.uniform(-math.pi, math.pi))
             for _ in range(60 if compiled else 20)]
    compiled = [camera.render(*pose, rng) for pose in poses]
    monkeypatch.setattr(kernels, "COMPILED", False)
    for pose, image in zip(poses, compiled):
        assert np.array_equal(camera.render(*pose, rng), image), f"the image from {pose} differs"


def numpy_first_hits(origin, directions, segments, circles, t_min):
    both = np.concatenate([ray_segment_distances(origin, directions, segments, t_min),
                           ray_circle_distances(origin, directions, circles, t_min)], axis=1)
    which = np.argmin(both, axis=1)
    return both[np.arange(both.shape[0]), which], which


@pytest.mark.parametrize("compiled, seed", [(False, seed) for seed in range(4)] +
                         [pytest.param(True, seed, marks=needs_numba) for seed in range(12)])
def test_first_hits_per_beam_are_the_numpy_argmin(compiled, seed):
    rng = np.random.default_rng(seed)
    origin, directions, _, segments, circles = random_scene(rng, 120 if compiled else 12, 6)
    kernel = kernels.first_hits if compiled else python_loops(kernels.first_hits)
    t_min = 0.12 * (seed % 2)
    got = kernel(origin, directions, segments, ray_circle_distances(origin, directions, circles, t_min), t_min)
    for a, b in zip(got, numpy_first_hits(origin, directions, segments, circles, t_min)):
        assert a.dtype == b.dtype and np.array_equal(a, b)


@pytest.mark.parametrize("compiled", [False, pytest.param(True, marks=needs_numba)])
def test_laser_coverage_marks_the_cells_of_the_numpy_code(compiled, monkeypatch):
    from minitask5.common.gridgeom import GridGeometry
    from minitask5.sim.coverage import LaserCoverage
    geometry = GridGeometry(0.05, -3.0, -2.5, 110 if compiled else 30, 90 if compiled else 25)
    beams = 360 if compiled else 24
    angles = np.linspace(-math.pi, math.pi, beams, endpoint=False)
    layers = {}
    for use_kernel in (True, False):
        monkeypatch.setattr(kernels, "COMPILED", use_kernel)
        if not compiled:
            monkeypatch.setattr(kernels, "mark_beams", python_loops(kernels.mark_beams))
        coverage = LaserCoverage(geometry)
        draw = np.random.default_rng(9)
        for _ in range(20):  # beams that end inside and beyond the grid, and beams that saw nothing
            lengths = np.where(draw.random(beams) < 0.2, 0.0, draw.uniform(0.1, 3.5, beams))
            coverage.add((draw.uniform(-3.5, 3.0), draw.uniform(-3.0, 2.5), draw.uniform(-3.0, 3.0)), angles, lengths)
        layers[use_kernel] = coverage.seen
    assert layers[True].any() and np.array_equal(layers[True], layers[False])


@needs_numba
def test_a_warmed_up_simulator_compiles_nothing_more_in_a_mission(tmp_path):
    from minitask5.evaluation.inprocess import run_inprocess
    import minitask5.evaluation.preload  # noqa: F401 - warms every kernel up, as the forkserver does
    compiled = [kernel.signatures[:] for kernel in KERNELS]
    run_inprocess(open_world("comp4034_training"), tmp_path, None, 2, 15.0)
    assert [kernel.signatures for kernel in KERNELS] == compiled


@pytest.mark.parametrize("compiled", [False, pytest.param(True, marks=needs_numba)])
def test_ray_cells_kernel_crosses_the_cells_of_the_numpy_code(compiled, monkeypatch):
    rng = np.random.default_rng(8)
    geometry = gridgeom.GridGeometry(0.05, -2.0, -1.5, 70 if compiled else 20, 60 if compiled else 15)
    if not compiled:
        monkeypatch.setattr(gridgeom, "_mark_crossed", python_loops(gridgeom._mark_crossed))
    for _ in range(30 if compiled else 4):  # ends inside and outside the grid, one beam of zero length
        origin = rng.uniform(-2.5, 2.0, 2)
        ends = np.vstack([origin + rng.uniform(-3.0, 3.0, (40 if compiled else 6, 2)), origin])
        cells = {}
        for use_kernel in (True, False):
            monkeypatch.setattr(gridgeom, "COMPILED", use_kernel)
            cells[use_kernel] = gridgeom.ray_cells(geometry, origin, ends)
        for a, b in zip(cells[True], cells[False]):
            assert a.dtype == b.dtype and np.array_equal(a, b)


def random_prices(rng, height, width):
    """Open floor (1.0), inflated cells, unknown (2.0) and walls (inf), in blobs and specks."""
    price = np.where(rng.random((height, width)) < 0.5, 1.0, 1.0 + 3.0 * rng.integers(0, 253, (height, width)) / 252.0)
    price[rng.random((height, width)) < 0.1] = 2.0
    price[rng.random((height, width)) < 0.15] = np.inf
    price[height // 3, : width - 3] = np.inf  # a wall with a gap
    return price


@pytest.mark.parametrize("compiled", [False, pytest.param(True, marks=needs_numba)])
def test_the_wave_kernel_gives_scipys_costs_and_the_same_paths(compiled, monkeypatch):
    rng = np.random.default_rng(11)
    size = (60, 80) if compiled else (12, 15)
    if not compiled:
        monkeypatch.setattr(gridgraph, "_wave", python_loops(gridgraph._wave))
    for trial in range(12 if compiled else 3):
        price = random_prices(rng, *size)
        if trial == 0:
            price[:] = 1.0  # open floor: ties everywhere
        start = (int(rng.integers(0, size[0])), int(rng.integers(0, size[1])))
        price[start] = 1.0
        limit = np.inf if trial % 3 else 0.8
        waves = {}
        for use_kernel in (True, False):
            monkeypatch.setattr(gridgraph, "COMPILED", use_kernel)
            waves[use_kernel] = gridgraph.cost_wave(price, 0.05, start, limit)
        assert np.isfinite(waves[True]).sum() > 1 and np.array_equal(waves[True], waves[False])
        reached = np.argwhere(np.isfinite(waves[False]))
        for goal in map(tuple, reached[rng.choice(len(reached), 5)]):
            monkeypatch.setattr(gridgraph, "COMPILED", True)
            early = gridgraph.cost_wave(price, 0.05, start, limit, stop_at=goal)
            assert early[goal] == waves[False][goal]
            full_path = gridgraph.path_back(waves[False], price, 0.05, start, goal)
            assert gridgraph.path_back(early, price, 0.05, start, goal) == full_path
            assert full_path[0] == start and full_path[-1] == goal


@pytest.mark.parametrize("compiled", [False, pytest.param(True, marks=needs_numba)])
def test_waves_from_many_starts_are_each_starts_wave(compiled, monkeypatch):
    """cost_waves (the oracle's pose-to-pose distances): per start, cost_wave's costs, kernel or scipy."""
    rng = np.random.default_rng(13)
    size = (40, 50) if compiled else (10, 12)
    if not compiled:
        monkeypatch.setattr(gridgraph, "_wave", python_loops(gridgraph._wave))
    price = random_prices(rng, *size)
    starts = np.argwhere(np.isfinite(price))[rng.choice(int(np.isfinite(price).sum()), 6, replace=False)]
    for use_kernel in (True, False):
        monkeypatch.setattr(gridgraph, "COMPILED", use_kernel)
        waves = gridgraph.cost_waves(price, 0.05, starts)
        assert waves.shape == (6, price.size)
        for row, start in enumerate(starts):
            assert np.array_equal(waves[row], gridgraph.cost_wave(price, 0.05, tuple(start)).ravel())
        assert np.isfinite(waves).sum() > 6


@pytest.mark.parametrize("compiled", [False, pytest.param(True, marks=needs_numba)])
def test_the_coverage_rays_kernels_reach_the_cells_of_the_numpy_code(compiled, monkeypatch):
    rng = np.random.default_rng(12)
    size = (50, 70) if compiled else (12, 16)
    geometry = gridgeom.GridGeometry(0.05, -1.0, -0.5, size[1], size[0])
    if not compiled:
        for name in ("_walk_rays", "_count_rays", "_first_blocked", "_cell_at"):
            monkeypatch.setattr(coverage, name, python_loops(getattr(coverage, name)))
    check = coverage.FloorCheck(1.2, lambda d: 0.02 + 0.05 * d)
    sizes = []
    for trial in range(10 if compiled else 3):
        occupied = rng.random(size) < 0.04
        known = rng.random(size) < 0.85
        x, y = rng.uniform(-1.2, 2.7), rng.uniform(-0.7, 2.2)  # some places outside the grid
        angles = rng.uniform(-math.pi, math.pi) + np.linspace(-0.54, 0.54, 16)
        near = 0.2 if trial % 2 else rng.uniform(0.0, 0.4, 16)
        xs, ys = rng.uniform(-1.0, 2.5, 5), rng.uniform(-0.5, 2.0, 5)
        batch = rng.uniform(-math.pi, math.pi, (5, 1)) + np.linspace(-0.54, 0.54, 16)[None, :]
        out = {}
        for use_kernel in (True, False):
            monkeypatch.setattr(coverage, "COMPILED", use_kernel)
            out[use_kernel] = (coverage.sight_and_check(occupied, geometry, x, y, angles, 2.5, 0.025, known, near,
                                                        check),
                               coverage.sight_and_check(occupied, geometry, x, y, angles, 2.5, 0.025, known),
                               coverage.counts_in_sight(occupied, geometry, xs, ys, batch, 2.5, 0.025, known, 0.2))
        (seen, vouched), (plain, none), counts = out[True]
        assert np.array_equal(seen, out[False][0][0]) and np.array_equal(vouched, out[False][0][1])
        assert np.array_equal(plain, out[False][1][0]) and none.size == 0 == out[False][1][1].size
        assert counts.dtype == out[False][2].dtype and np.array_equal(counts, out[False][2])
        sizes.append((seen.size, vouched.size, int(counts.sum())))
    assert all(min(column) < max(column) for column in zip(*sizes)), sizes  # empty and full cases among them
