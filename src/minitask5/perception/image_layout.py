"""Whether a camera message adds up before its bytes are read (sensor_msgs/Image and CompressedImage).

An Image's ``data`` holds ``height`` rows of ``step`` bytes each, a row holding ``width`` pixels
of the encoding's channels (uint8 here); a CompressedImage's ``format`` names its codec
(image_transport writes e.g. ``"rgb8; jpeg compressed bgr8"``; raspicam_node writes ``"jpeg"``).
Each check returns what is wrong, naming the message's field, or None.
"""
from __future__ import annotations

from typing import Optional

# encodings of 8-bit images the explorer reads, and their channels
CHANNELS = {"rgb8": 3, "bgr8": 3, "rgba8": 4, "bgra8": 4, "mono8": 1}
CODECS = ("jpeg", "jpg", "png")


def raw_image_problem(encoding: str, width: int, height: int, step: int, data_size: int) -> Optional[str]:
    """What makes an Image unreadable (naming the field), or None. ``data_size`` is len(data) in bytes."""
    if encoding not in CHANNELS:
        return f"field encoding is {encoding!r}; need one of {', '.join(CHANNELS)}"
    if width <= 0 or height <= 0:
        return f"fields width and height are {width} x {height}; need at least 1 x 1"
    row = width * CHANNELS[encoding]
    if step < row:
        return f"field step is {step} bytes, but a row of {width} {encoding} pixels takes {row}"
    if data_size != step * height:
        return f"field data holds {data_size} bytes, but height {height} x step {step} makes {step * height}"
    return None


def compressed_image_problem(image_format: str, data_size: int) -> Optional[str]:
    """What makes a CompressedImage unreadable before decoding (naming the field), or None."""
    if data_size == 0:
        return "field data is empty"
    codec = image_format.lower()
    if image_format and not any(name in codec for name in CODECS):
        return f"field format is {image_format!r}; need a jpeg or png image"
    return None
