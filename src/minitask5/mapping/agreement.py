"""How well two occupancy grids of the same place agree (e.g. maps from two halves of one recording).

Both grids must share one geometry. On the cells observed in both: ``agreement`` is the share on
which both say occupied or both say not occupied; ``occupied_iou`` is the intersection over
union of their occupied cells, the stricter figure (walls must land on the same 5 cm cells).
"""
from __future__ import annotations

from dataclasses import dataclass

from minitask5.mapping.occupancy import OccupancyGrid


@dataclass(frozen=True)
class Agreement:
    shared_cells: int
    agreement: float
    occupied_iou: float


def map_agreement(a: OccupancyGrid, b: OccupancyGrid) -> Agreement:
    """Agreement of two grids on one geometry (ValueError otherwise)."""
    if a.geometry != b.geometry:
        raise ValueError(f"grids differ in geometry: {a.geometry} and {b.geometry}")
    both = a.observed & b.observed
    occupied_a, occupied_b = a.occupied() & both, b.occupied() & both
    shared = int(both.sum())
    same = (occupied_a == occupied_b) & both
    union = int((occupied_a | occupied_b).sum())
    return Agreement(shared, float(same.sum()) / shared if shared else 0.0,
                     float((occupied_a & occupied_b).sum()) / union if union else 0.0)
