"""dynamic_reconfigure for a node's live parameters, so that rqt_reconfigure can tune a running robot.

The config type is built from the node's ParamSpecs (minitask5.reconfigure) instead of a
generated .cfg module. Without python3-dynamic-reconfigure the node runs on, with a warning.
"""
from __future__ import annotations

from typing import Any, Callable, Dict, Optional, Sequence

import rospy

from minitask5.common.params import ParamError, ParamSpec
from minitask5.reconfigure import changed_values, config_type


def serve_live_params(specs: Sequence[ParamSpec], values: Dict[str, Any],
                      on_change: Callable[[Dict[str, Any]], None]) -> Optional[object]:
    """Serve the ``live`` specs under the node's private namespace; ``on_change`` gets validated changes.

    ``values`` are the node's current parameters (the server starts from them). Returns the
    server, or None when dynamic_reconfigure is not installed.
    """
    try:
        from dynamic_reconfigure.server import Server
    except ImportError:
        rospy.logwarn(f"{rospy.get_name()}: python3-dynamic-reconfigure is not installed: no live tuning")
        return None
    current = dict(values)

    def callback(config, _level):
        try:
            changes = changed_values(specs, current, dict(config))
        except ParamError as err:
            rospy.logerr(f"{rospy.get_name()}: {err}; the change is refused")
            for name in current:
                if name in config:
                    config[name] = current[name]
            return config
        current.update(changes)
        if changes:
            on_change(changes)
        return config

    return Server(config_type(specs, values), callback)
