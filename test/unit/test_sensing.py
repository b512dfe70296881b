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
