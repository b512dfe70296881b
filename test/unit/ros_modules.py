"""ROS modules the unit tier needs for a few tests (imported as ``ros_modules``: pytest puts this folder on
sys.path).

Under Debian's interpreter every ROS module is a test dependency and a missing one fails the test. The
Noetic-version tier (``make test-noetic``) runs the unit tier in a virtual environment of Python 3.8 with
Ubuntu 20.04's numpy, OpenCV, SciPy and PyYAML but without ROS, and sets ``MINITASK5_WITHOUT_ROS=1``:
there a test that needs a ROS module is skipped, naming the module.
"""
import importlib
import os

import pytest

WITHOUT_ROS = os.environ.get("MINITASK5_WITHOUT_ROS") == "1"


def ros_module(name: str):
    """The module ``name`` (e.g. ``roslaunch.config``); skips the test only in the tier without ROS."""
    if not WITHOUT_ROS:
        return importlib.import_module(name)
    return pytest.importorskip(name, reason=f"needs the ROS module {name} (the Noetic-version tier has no ROS)")
