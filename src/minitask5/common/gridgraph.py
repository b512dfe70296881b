"""Shortest paths on an 8-connected grid with per-cell costs (Dijkstra).

A cost grid gives each cell the price (per metre) of driving through it: 1.0 for open
floor, more near obstacles, ``inf`` where the robot may not go. An edge between
neighbours costs its length (m) times the mean price of its two cells.

The wave is a compiled kernel (a binary heap over the grid's implicit edges) where numba is
installed (common/compiled.py), else scipy's Dijkstra over the grid's sparse graph. Both give the same
costs, bit for bit: a cell's cost is the least of its neighbours' costs plus the edge, which no visiting
order changes. Paths are read back from the costs by one rule (:func:`path_back`), not from a heap's
predecessors, whose ties depend on the heap: the same path either way.
"""
from __future__ import annotations

import math
from functools import lru_cache
from typing import List, Optional, Tuple

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from minitask5.common.compiled import COMPILED, compile_loops

NEIGHBOURS = ((-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1))
Cell = Tuple[int, int]
FINITE_MAX = float(np.finfo(float).max)
TIE_TOLERANCE = 1e-9  # relative: sums of the same edges in another order differ by rounding, no more


@lru_cache(maxsize=4)
def _edges(height: int, width: int) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """CSR structure of the 8-connected grid: (indptr, sources, targets, lengths in cells)."""
    index = np.arange(height * width).reshape(height, width)
    sources, targets, lengths = [], [], []
    for dr, dc in NEIGHBOURS:
        r0, r1 = max(0, -dr), height - max(0, dr)
        c0, c1 = max(0, -dc), width - max(0, dc)
        a = index[r0:r1, c0:c1].ravel()
        sources.append(a)
        targets.append(index[r0 + dr:r1 + dr, c0 + dc:c1 + dc].ravel())
        lengths.append(np.full(a.size, np.hypot(dr, dc)))
    src, dst, length = np.concatenate(sources), np.concatenate(targets), np.concatenate(lengths)
    order = np.lexsort((dst, src))
    src, dst, length = src[order], dst[order], length[order]
    indptr = np.searchsorted(src, np.arange(height * width + 1))
    for array in (indptr, src, dst, length):
        array.setflags(write=False)
    return indptr, src, dst, length


@lru_cache(maxsize=4)
def _half_lengths(height: int, width: int, resolution: float) -> Tuple[np.ndarray, np.ndarray]:
    """Per edge of :func:`_edges`, half its length (m), and the number of edges leaving each cell."""
    indptr, _, _, length = _edges(height, width)
    half = length * resolution * 0.5
    half.setflags(write=False)
    return half, np.diff(indptr)


def grid_graph(price: np.ndarray, resolution: float) -> csr_matrix:
    """The 8-connected graph of a grid: edge weight = length (m) x the mean price of its two cells."""
    height, width = price.shape
    indptr, _, dst, _ = _edges(height, width)
    half, degree = _half_lengths(height, width, resolution)
    flat = price.ravel()
    weights = half * (np.repeat(flat, degree) + flat[dst])  # sources come in order, degree edges each
    return csr_matrix((weights, dst, indptr), shape=(height * width, height * width))


def cost_wave(price: np.ndarray, resolution: float, start: Cell, limit: float = np.inf,
              stop_at: Optional[Cell] = None) -> np.ndarray:
    """Path cost (price x m) from ``start`` to every cell, (H, W); ``inf`` where no way leads.

    Cells beyond ``limit`` are left at ``inf``. ``price`` is (H, W) with ``inf`` for blocked cells. With
    ``stop_at`` the wave may stop once that cell's cost is known: then only cells cheaper than it are sure to
    hold their final cost (enough for :func:`path_back` to it); others may be higher or ``inf``.
    """
    height, width = price.shape
    if COMPILED:
        target = -1 if stop_at is None else stop_at[0] * width + stop_at[1]
        costs = np.full(height * width, np.inf)
        _wave(np.ascontiguousarray(price, dtype=np.float64).ravel(), height, width, resolution,
              start[0] * width + start[1], min(limit, FINITE_MAX), target, costs)
        return costs.reshape(price.shape)
    graph = grid_graph(price, resolution)
    # A finite limit keeps blocked cells (cost inf) out of the heap; with inf scipy scans every cell.
    costs = dijkstra(graph, indices=start[0] * width + start[1], limit=min(limit, FINITE_MAX))
    return costs.reshape(price.shape)


def cost_waves(price: np.ndarray, resolution: float, starts: np.ndarray) -> np.ndarray:
    """:func:`cost_wave` from each of ``starts`` (N, 2: rows, cols), as rows of an (N, H * W) array: the compiled
    wave once per start, or scipy's Dijkstra from all of them at once (one graph; its full scan of every cell
    made the evaluation's oracle take a second a world)."""
    if COMPILED:
        return np.stack([cost_wave(price, resolution, (int(row), int(col))).ravel() for row, col in starts])
    height, width = price.shape
    flat = starts[:, 0] * width + starts[:, 1]
    return dijkstra(grid_graph(price, resolution), indices=flat).reshape(len(flat), height * width)


def path_back(costs: np.ndarray, price: np.ndarray, resolution: float, start: Cell, goal: Cell
              ) -> Optional[List[Cell]]:
    """Cells from ``start`` to ``goal`` down the ``costs`` of :func:`cost_wave` over ``price``, or None.

    From the goal back, each step goes to a neighbour the wave could have come from (its cost plus the edge
    is the cell's cost, to rounding: TIE_TOLERANCE); of several, to the one nearest the straight line from the
    start to the goal, so that open floor gives a straight path rather than a heap's staircase.
    """
    height, width = costs.shape
    if not (0 <= goal[0] < height and 0 <= goal[1] < width) or not math.isfinite(costs[goal]):
        return None
    steps = [(dr, dc, 0.5 * resolution * math.hypot(dr, dc)) for dr, dc in NEIGHBOURS]
    line_r, line_c = goal[0] - start[0], goal[1] - start[1]
    cells = [goal]
    row, col = goal
    while (row, col) != start:
        here, best, best_off = costs[row, col], None, math.inf
        for dr, dc, half in steps:
            r, c = row + dr, col + dc
            if not (0 <= r < height and 0 <= c < width):
                continue
            before = costs[r, c]
            if before + half * (price[r, c] + price[row, col]) > here + TIE_TOLERANCE * max(here, 1.0):
                continue
            off = abs((r - start[0]) * line_c - (c - start[1]) * line_r)
            if off < best_off:
                best, best_off = (r, c), off
        if best is None:
            return None
        row, col = best
        cells.append(best)
    return cells[::-1]


def warm_up() -> None:
    """Compile (or load from numba's cache) :func:`cost_wave`'s kernel now rather than at the first plan."""
    if COMPILED:
        cost_wave(np.ones((2, 2)), 0.05, (0, 0))


@compile_loops
def _wave(price: np.ndarray, height: int, width: int, resolution: float, start: int, limit: float, target: int,
          costs: np.ndarray) -> None:
    """:func:`cost_wave` as a kernel: Dijkstra from flat cell ``start`` over ``price`` (H * W,) into ``costs``
    (H * W,, all inf on entry), with a binary heap of (cost, cell) and stale entries skipped when popped; the
    same edge costs as :func:`grid_graph` (half the length x the two prices' sum), nothing beyond ``limit``,
    stopping once ``target`` (>= 0) is popped."""
    heap_cost = np.empty(8 * height * width + 1)
    heap_cell = np.empty(8 * height * width + 1, np.int64)
    done = np.zeros(height * width, np.bool_)
    d_row = (-1, -1, -1, 0, 0, 1, 1, 1)
    d_col = (-1, 0, 1, -1, 1, -1, 0, 1)
    half = np.empty(8)
    for k in range(8):
        half[k] = math.hypot(d_row[k], d_col[k]) * resolution * 0.5
    costs[start] = 0.0
    heap_cost[0], heap_cell[0], size = 0.0, start, 1
    while size > 0:
        cost, cell = heap_cost[0], heap_cell[0]
        size -= 1
        _sift_down(heap_cost, heap_cell, size)
        if done[cell] or cost > costs[cell]:
            continue
        done[cell] = True
        if cell == target:
            return
        row, col = cell // width, cell % width
        for k in range(8):
            r, c = row + d_row[k], col + d_col[k]
            if r < 0 or r >= height or c < 0 or c >= width:
                continue
            other = r * width + c
            if done[other]:
                continue
            through = cost + half[k] * (price[cell] + price[other])
            if through < costs[other] and through <= limit:
                costs[other] = through
                heap_cost[size], heap_cell[size] = through, other
                _sift_up(heap_cost, heap_cell, size)
                size += 1


@compile_loops
def _sift_up(heap_cost: np.ndarray, heap_cell: np.ndarray, at: int) -> None:
    cost, cell = heap_cost[at], heap_cell[at]
    while at > 0:
        parent = (at - 1) >> 1
        if heap_cost[parent] <= cost:
            break
        heap_cost[at], heap_cell[at] = heap_cost[parent], heap_cell[parent]
        at = parent
    heap_cost[at], heap_cell[at] = cost, cell


@compile_loops
def _sift_down(heap_cost: np.ndarray, heap_cell: np.ndarray, size: int) -> None:
    """Move the last entry (index ``size``) to the root and down into place: the heap's pop."""
    cost, cell = heap_cost[size], heap_cell[size]
    at = 0
    while True:
        child = 2 * at + 1
        if child >= size:
            break
        if child + 1 < size and heap_cost[child + 1] < heap_cost[child]:
            child += 1
        if heap_cost[child] >= cost:
            break
        heap_cost[at], heap_cell[at] = heap_cost[child], heap_cell[child]
        at = child
    heap_cost[at], heap_cell[at] = cost, cell
