"""A rospy subscriber that subscribes again when its publisher is listed but not connected.

See minitask5.watch for why. ``check()`` is called from a node's timer; it asks the master at
most once a second, and only while the subscriber has no connection.
"""
from __future__ import annotations

import time

import rospy

from minitask5.watch import ConnectionWatch

CHECK_PERIOD = 1.0  # s of wall time between two looks


class WatchedSubscriber:
    def __init__(self, topic: str, msg_type, callback, patience: float = 5.0, **kwargs):
        self._args, self._kwargs = (topic, msg_type, callback), kwargs
        self.subscriber = rospy.Subscriber(topic, msg_type, callback, **kwargs)
        self.watch = ConnectionWatch(patience)
        self.resubscribed = 0
        self._next_check = 0.0

    @property
    def topic(self) -> str:
        return self.subscriber.resolved_name

    def check(self) -> None:
        """Subscribe again if the master has listed a publisher that is not connected for ``patience`` s."""
        now = time.monotonic()
        if now < self._next_check:
            return
        self._next_check = now + CHECK_PERIOD
        connected = self.subscriber.get_num_connections() > 0
        listed = False if connected else self._publisher_listed()
        if self.watch.update(now, connected, listed):
            rospy.logwarn(f"{rospy.get_name()}: {self.topic} has a publisher but no connection to it for "
                          f"{self.watch.patience:.0f} s: subscribing again")
            self.subscriber.unregister()
            self.subscriber = rospy.Subscriber(*self._args, **self._kwargs)
            self.resubscribed += 1

    def _publisher_listed(self) -> bool:
        try:
            published = rospy.get_published_topics()  # [topic, type] of every topic with a publisher
        except Exception:  # the master is away: nothing to reconnect to
            return False
        return any(topic == self.topic for topic, _ in published)
