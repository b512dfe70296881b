"""The points the navigator's safety check takes from a scan (navigation/sensing.py)."""
import math

import numpy as np

from minitask5.navigation.sensing import SMOOTH_BAND, smoothed_hits
from minitask5.scan import classify_scan

INCREMENT = math.radians(1.0)


def scan_of(ranges):
    return classify_scan(np.asarray(ranges, dtype=float), -len(ranges) / 2 * INCREMENT, INCREMENT, 0.12, 3.5)


def wall_ranges(distance, count):
    """Ranges (m) to a straight wall ``distance`` m ahead of the laser, beams centred on its normal."""
    angles = (np.arange(count) - count / 2) * INCREMENT
    return distance / np.cos(angles)


def test_a_noisy_wall_comes_out_nearer_its_true_line_and_no_hit_moves_more_than_the_band():
    rng = np.random.default_rng(3)
    true = wall_ranges(0.3, 61)
    noisy = true + rng.normal(0.0, 0.01, true.size)
    scan = scan_of(noisy)
    smooth = smoothed_hits(scan)
    nearest_raw = np.min(scan.hits[:, 0])
    nearest_smooth = np.min(smooth[:, 0])
    assert nearest_raw < 0.3 - 0.015 and nearest_smooth > 0.3 - 0.012  # the noise's nearest point, taken in
    moved = np.hypot(*(smooth - scan.hits).T)
    assert np.max(moved) <= SMOOTH_BAND + 1e-9


def test_a_thin_leg_in_front_of_a_wall_and_the_scan_s_ends_are_kept_as_they_are():
    ranges = wall_ranges(2.0, 41)
    ranges[20] = 0.4  # one beam on a chair leg 0.4 m away
    scan = scan_of(ranges)
    smooth = smoothed_hits(scan)
    leg = np.argmin(scan.hit_ranges)
    assert np.allclose(smooth[leg], scan.hits[leg])
    assert np.allclose(smoothed_hits(scan_of([1.0, 1.2])), scan_of([1.0, 1.2]).hits)  # too few beams to judge


def test_beams_either_side_of_a_gap_in_the_returns_are_not_neighbours():
    ranges = np.full(21, 1.0)
    ranges[13:] = 1.03  # another surface beyond a gap of no returns
    ranges[8:13] = np.inf  # the hits of beams 7 and 13 lie next to each other in the hits, 6 beams apart
    ranges[7] = 1.02
    radii = np.hypot(*smoothed_hits(scan_of(ranges)).T)
    assert np.isclose(radii[7], 1.0)  # its own side's median (with the far side's 1.03s: 1.02, unchanged)


def test_near_points_smooth_a_scan_once_and_take_the_tile_cells_at_each_call_s_pose(monkeypatch):
    import minitask5.navigation.sensing as sensing
    from minitask5.common.gridgeom import GridGeometry
    from minitask5.navigation.costmap import Costmap, CostmapConfig

    costmap = Costmap(CostmapConfig())
    tiles = np.zeros((40, 40), dtype=np.int8)
    tiles[20, 25] = 100  # one tile cell at (1.275, 1.025) m
    costmap.set_static(np.zeros((40, 40), dtype=np.int8), GridGeometry(0.05, 0.0, 0.0, 40, 40))
    costmap.set_keepout(tiles, GridGeometry(0.05, 0.0, 0.0, 40, 40))
    calls = []
    monkeypatch.setattr(sensing, "smoothed_hits", lambda scan: calls.append(scan) or scan.hits)
    near = sensing.NearPoints()
    scan = scan_of(wall_ranges(0.5, 21))
    first, clearance = near(scan, (0.0, 0.0, 0.0), costmap, (1.0, 1.0, 0.0))
    second, _ = near(scan, (0.0, 0.0, 0.0), costmap, (1.2, 1.0, 0.0))
    assert len(calls) == 1 and abs(clearance - 0.5) < 1e-9
    assert np.allclose(first[-1], (0.275, 0.025)) and np.allclose(second[-1], (0.075, 0.025))
    near(scan_of(wall_ranges(0.4, 21)), (0.0, 0.0, 0.0), costmap, (1.0, 1.0, 0.0))
    assert len(calls) == 2
