"""When a subscription that has lost its publisher should be made again.

rospy connects a subscriber to each publisher the master lists, but does not try again when that
connection fails to come up (a request lost under load) or is closed by the other side (a Wi-Fi
blip, a publisher's restart on the same port): the master still lists the publisher, the
subscriber has no connection, and no message ever arrives. The cure is to subscribe again; this
decides when, from what the ROS layer observes. No ROS imports; times in seconds.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional


@dataclass
class ConnectionWatch:
    """Says to subscribe again once a listed publisher has stayed unconnected for ``patience`` s."""

    patience: float = 5.0  # s
    _unconnected_since: Optional[float] = None

    def update(self, now: float, connected: bool, publisher_listed: bool) -> bool:
        """True when the subscription should be made again now (then the clock starts afresh)."""
        if connected or not publisher_listed:
            self._unconnected_since = None
            return False
        if self._unconnected_since is None:
            self._unconnected_since = now
            return False
        if now - self._unconnected_since >= self.patience:
            self._unconnected_since = None
            return True
        return False
