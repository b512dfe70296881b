"""rospy subscribers that subscribe again when their publisher is listed but not connected.

See minitask5.common.watch for why. ``WatchedSubscribers.check()`` is called from a node's timer; it asks
the master at most once a second, once for all, and only while one of them has no connection.
"""
from __future__ import annotations

import time
from typing import List

import rospy

from minitask5.common.watch import ConnectionWatch

CHECK_PERIOD = 1.0  # s of wall time between two looks


class WatchedSubscriber:
    """A rospy.Subscriber and the watch over its connection."""

    def __init__(self, topic: str, msg_type, callback, patience: float = 5.0, **kwargs):
        self._args, self._kwargs = (topic, msg_type, callback), kwargs
        self.subscriber = rospy.Subscriber(topic, msg_type, callback, **kwargs)
        self.watch = ConnectionWatch(patience)
        self.resubscribed = 0

    @property
    def topic(self) -> str:
        return self.subscriber.resolved_name

    def connected(self) -> bool:
        return self.subscriber.get_num_connections() > 0

    def update(self, now: float, connected: bool, publisher_listed: bool) -> None:
        """Subscribe again if the watch says so."""
        if self.watch.update(now, connected, publisher_listed):
            rospy.logwarn(f"{rospy.get_name()}: {self.topic} has a publisher but no connection to it for "
                          f"{self.watch.patience:.0f} s: subscribing again")
            self.subscriber.unregister()
            self.subscriber = rospy.Subscriber(*self._args, **self._kwargs)
            self.resubscribed += 1


class WatchedSubscribers:
    """The watched subscribers of a node, checked together."""

    def __init__(self, subscribers: List[WatchedSubscriber]):
        self.subscribers = subscribers
        self._next_check = 0.0

    def check(self) -> None:
        now = time.monotonic()
        if now < self._next_check:
            return
        self._next_check = now + CHECK_PERIOD
        connected = [s.connected() for s in self.subscribers]
        published = set() if all(connected) else _published_topics()
        for subscriber, is_connected in zip(self.subscribers, connected):
            subscriber.update(now, is_connected, subscriber.topic in published)


def _published_topics() -> set:
    """Names of the topics the master lists a publisher for (none when the master cannot be reached)."""
    try:
        return {topic for topic, _ in rospy.get_published_topics()}
    except Exception:  # the master is away: nothing to reconnect to
        return set()
