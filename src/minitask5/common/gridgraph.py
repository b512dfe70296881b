"""Shortest paths on an 8-connected grid with per-cell costs (Dijkstra, in scipy's C code).

A cost grid gives each cell the price (per metre) of driving through it: 1.0 for open
floor, more near obstacles, ``inf`` where the robot may not go. An edge between
neighbours costs its length (m) times the mean price of its two cells. The edge structure
of a grid shape is built once and reused; only the prices change between plans.
"""
from __future__ import annotations

from functools import lru_cache
from typing import List, Optional, Tuple

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

NEIGHBOURS = ((-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1))
Cell = Tuple[int, int]
FINITE_MAX = float(np.finfo(float).max)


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


def cost_wave(price: np.ndarray, resolution: float, start: Cell, limit: float = np.inf
              ) -> Tuple[np.ndarray, np.ndarray]:
    """Path cost (price x m) from ``start`` to every cell, and each cell's predecessor (flat index, -9999 none).

    Cells beyond ``limit`` are left at ``inf``. ``price`` is (H, W) with ``inf`` for blocked cells.
    """
    graph = grid_graph(price, resolution)
    width = price.shape[1]
    # A finite limit keeps blocked cells (cost inf) out of the heap; with inf scipy scans every cell.
    costs, predecessors = dijkstra(graph, indices=start[0] * width + start[1], return_predecessors=True,
                                   limit=min(limit, FINITE_MAX))
    return costs.reshape(price.shape), predecessors


def path_to(predecessors: np.ndarray, width: int, start: Cell, goal: Cell) -> Optional[List[Cell]]:
    """Cells from ``start`` to ``goal`` following ``predecessors`` from :func:`cost_wave`, or None."""
    start_flat, node = start[0] * width + start[1], goal[0] * width + goal[1]
    cells = [node]
    while node != start_flat:
        node = int(predecessors[node])
        if node < 0:
            return None
        cells.append(node)
    return [(n // width, n % width) for n in reversed(cells)]
