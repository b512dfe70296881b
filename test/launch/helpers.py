"""Small helpers shared by the launch-level tests (imported as ``helpers``: pytest puts this folder on sys.path)."""
import threading
import time


def wait_for(predicate, timeout: float, period: float = 0.05) -> bool:
    """Poll ``predicate`` until it is true (True) or ``timeout`` wall seconds pass (False)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(period)
    return False


class Recorder:
    """Every message of a topic, converted and kept in order (thread-safe)."""

    def __init__(self, rospy, topic, kind, convert=lambda msg: msg):
        self._lock = threading.Lock()
        self.values = []
        self._convert = convert
        self.subscriber = rospy.Subscriber(topic, kind, self._store, queue_size=100)

    def _store(self, msg):
        with self._lock:
            self.values.append(self._convert(msg))

    def snapshot(self):
        with self._lock:
            return list(self.values)

    def close(self):
        self.subscriber.unregister()
