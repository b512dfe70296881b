"""Camera messages to rgb8 pixels through cv_bridge, checked first (sensor_msgs/Image, CompressedImage).

A message that does not add up (see :mod:`minitask5.perception.image_layout`) or that cv_bridge
or the codec cannot read gives its problem, naming the field, instead of pixels; the caller logs
it against the topic and drops the message.
"""
from __future__ import annotations

from typing import Optional, Tuple

import cv2
import numpy as np
from cv_bridge import CvBridge, CvBridgeError

from minitask5.perception.image_layout import CHANNELS, compressed_image_problem, raw_image_problem

BRIDGE = CvBridge()
Pixels = Optional[np.ndarray]


def raw_to_rgb(msg) -> Tuple[Pixels, Optional[str]]:
    """(H, W, 3) uint8 rgb8 pixels of a sensor_msgs/Image, or None and what is wrong with it."""
    problem = raw_image_problem(msg.encoding, msg.width, msg.height, msg.step, len(msg.data))
    if problem is not None:
        return None, problem
    row = msg.width * CHANNELS[msg.encoding]
    if msg.step != row:  # cv_bridge reads rows as packed: drop the padding first
        rows = np.frombuffer(msg.data, np.uint8).reshape(msg.height, msg.step)[:, :row]
        msg = type(msg)(header=msg.header, height=msg.height, width=msg.width, encoding=msg.encoding,
                        is_bigendian=msg.is_bigendian, step=row, data=rows.tobytes())
    try:
        return np.ascontiguousarray(BRIDGE.imgmsg_to_cv2(msg, desired_encoding="rgb8")), None
    except (CvBridgeError, TypeError, ValueError) as err:
        return None, f"cv_bridge could not convert it: {err}"


def compressed_to_rgb(msg) -> Tuple[Pixels, Optional[str]]:
    """(H, W, 3) uint8 rgb8 pixels of a sensor_msgs/CompressedImage, or None and what is wrong with it."""
    problem = compressed_image_problem(msg.format, len(msg.data))
    if problem is not None:
        return None, problem
    try:
        pixels = BRIDGE.compressed_imgmsg_to_cv2(msg, desired_encoding="rgb8")
    except (CvBridgeError, cv2.error, TypeError, ValueError, AttributeError):  # bad data decodes to nothing
        pixels = None
    if pixels is None or pixels.ndim != 3:
        return None, f"field data could not be decoded as {msg.format or 'an image'}"
    return np.ascontiguousarray(pixels), None
