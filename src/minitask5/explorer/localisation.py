"""Where the explorer's global frame comes from: another node's localiser, its own scan matching, or
odometry alone.

A robot with amcl, a SLAM node or the simulator's localisation gets ``map -> odom`` through tf. A
real TurtleBot3 exploring without a map and without SLAM has none: then the explorer corrects its
odometry itself by matching each scan to the walls it has mapped
(:class:`minitask5.mapping.scan_match.ScanMatcher`) and publishes ``map -> odom``, as a localiser
would. ``~localise`` chooses: ``auto`` (its own only when nobody else publishes the global frame
within ``~localise_wait`` s), ``always`` or ``never`` (then, without a global frame, it falls back
to ``odom`` and drift is never corrected).
"""
from __future__ import annotations

from typing import Optional

MODES = ("auto", "always", "never")
TF, OWN, ODOMETRY = "tf", "own", "odometry"
ODOMETRY_FALLBACK_WAIT = 5.0  # s: with localise never, how long to wait for a global frame before using odom


def localisation_source(mode: str, global_frame_on_tf: bool, odometry_on_tf: bool, waited: float,
                        wait: float) -> Optional[str]:
    """Which source to use (TF, OWN, ODOMETRY), or None while it is too early to say.

    ``global_frame_on_tf``: tf can give the robot's pose in the global frame (someone publishes it);
    ``odometry_on_tf``: tf can give it in the odom frame; ``waited`` (s): since the first try.
    """
    if mode not in MODES:
        raise ValueError(f"localise must be one of {', '.join(MODES)}, got {mode!r}")
    if mode == "always":
        return OWN if odometry_on_tf else None
    if global_frame_on_tf:
        return TF
    if mode == "auto":
        return OWN if odometry_on_tf and waited >= wait else None
    return ODOMETRY if odometry_on_tf and waited >= ODOMETRY_FALLBACK_WAIT else None
