"""The newest usable scan of the laser topic, for the explorer and the navigator.

A malformed or blind scan is named (throttled, by the caller) and dropped: it does not replace
the last good one, so one bad message among good ones (another publisher, a glitch) does not stop
the robot. Blindness is still caught: a good scan older than the node's ``~scan_timeout`` stops it.
A scan stamped more than ``MAX_AHEAD`` s after the node's clock is refused too: it would never grow
stale, and whatever it showed would stay around the robot for good.
"""
from __future__ import annotations

from typing import Optional

from sensor_msgs.msg import LaserScan

from minitask5.ros.conversions import classify_laser_scan
from minitask5.scan import ScanPoints

MAX_AHEAD = 1.0  # s a scan's stamp may lie ahead of the node's clock (clocks of two machines differ a little)


class LatestGoodScan:
    def __init__(self, no_return_zero: str):
        self.no_return_zero = no_return_zero
        self.scan: Optional[LaserScan] = None  # the newest usable scan
        self.points: Optional[ScanPoints] = None  # its classified beams
        self.problem: Optional[str] = None  # what was wrong with the newest message, while it is the newest
        self._seen: Optional[LaserScan] = None

    def update(self, msg: Optional[LaserScan], now: float) -> None:
        """Take the newest message (each one is classified once); ``now`` is the node's clock (s)."""
        if msg is None or msg is self._seen:
            return
        self._seen = msg
        points, self.problem = classify_laser_scan(msg, self.no_return_zero)
        if points is None:
            return  # what is wrong with the ranges is named before the stamp
        ahead = msg.header.stamp.to_sec() - now
        if ahead > MAX_AHEAD:
            self.problem = f"header.stamp is {ahead:.1f} s ahead of this node's clock"
            return
        self.scan, self.points = msg, points
