"""Who is connected to a node's topics, for :class:`minitask5.sim.pacing.StartupGate`: per topic, the other
ends the ROS master lists (subscribers of what the node publishes, publishers of what it subscribes to; the
node itself left out) against the connections the node has made to them."""
from __future__ import annotations

from typing import Dict, Iterable, List, Tuple

import rosgraph
import rospy


def connection_counts(publishers: Iterable[rospy.Publisher], subscribers: Iterable[rospy.Subscriber]
                      ) -> Dict[str, Tuple[int, int]]:
    """Per resolved topic (a subscribed one as ``<topic> (in)``): (other ends registered with the master,
    other ends connected). An unreachable master gives no topics (nothing to wait for)."""
    me = rospy.get_name()
    try:
        publishing, subscribing, _ = rosgraph.Master(me).getSystemState()
    except (rosgraph.MasterError, OSError) as err:
        rospy.logwarn_throttle(5.0, f"{me}: cannot ask the master who is on its topics: {err}")
        return {}

    def others(listing: List) -> Dict[str, int]:
        return {topic: sum(node != me for node in nodes) for topic, nodes in listing}

    readers, writers = others(subscribing), others(publishing)
    counts = {pub.resolved_name: (readers.get(pub.resolved_name, 0), pub.get_num_connections())
              for pub in publishers}
    counts.update({f"{sub.resolved_name} (in)": (writers.get(sub.resolved_name, 0), sub.get_num_connections())
                   for sub in subscribers})
    return counts
