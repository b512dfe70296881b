"""A node's ``~heartbeat`` (std_msgs/Header): the sim time of each decision cycle it finished, sent once the
cycle's commands are out (a simulator in lockstep with its nodes steps on only then).

The embedded simulator does not let sim time run more than its sync lag ahead of a synced node's
latest heartbeat. A node's first cycle is due one period after its timer was made; when the
clock had already passed the lag by then, that cycle never came and the simulator waited out its
startup timeout (30 s). So until its first cycle, the node beats on wall time (every
``WALL_PERIOD`` s) with the sim time it sees, which lets sim time run on to that first cycle.
"""
from __future__ import annotations

import threading

import rospy
from std_msgs.msg import Header

WALL_PERIOD = 0.1  # s of wall time between two beats before the first cycle


class Heartbeat:
    def __init__(self, topic: str = "~heartbeat"):
        self.publisher = rospy.Publisher(topic, Header, queue_size=1)
        self._cycled = threading.Event()
        self._thread = threading.Thread(target=self._until_first_cycle, name="heartbeat", daemon=True)

    def start(self) -> None:
        """Beat on wall time until the first :meth:`beat` (call it when the decision timer is made)."""
        self._thread.start()

    def beat(self, stamp: rospy.Time) -> None:
        """A decision cycle for sim time ``stamp`` is done."""
        self._cycled.set()
        self.publisher.publish(Header(stamp=stamp))

    def _until_first_cycle(self) -> None:
        while not self._cycled.is_set() and not rospy.is_shutdown():
            try:
                self.publisher.publish(Header(stamp=rospy.Time.now()))
            except rospy.ROSException:  # shutting down
                return
            self._cycled.wait(WALL_PERIOD)
