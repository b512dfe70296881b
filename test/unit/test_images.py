"""Camera messages checked before use, then turned into rgb8 pixels through cv_bridge."""
import cv2
import numpy as np
import pytest
from ros_modules import ros_module

from minitask5.perception.image_layout import compressed_image_problem, raw_image_problem


def test_a_raw_image_that_does_not_add_up_is_named_by_its_field():
    assert raw_image_problem("rgb8", 640, 480, 1920, 921600) is None
    assert raw_image_problem("rgb8", 640, 480, 1920, 100) == \
        "field data holds 100 bytes, but height 480 x step 1920 makes 921600"  # the truncated image of issue 16
    assert raw_image_problem("rgb8", 640, 480, 1000, 480000).startswith("field step is 1000 bytes, but a row")
    assert raw_image_problem("16UC1", 4, 4, 8, 32).startswith("field encoding is '16UC1'; need one of rgb8")
    assert raw_image_problem("mono8", 0, 4, 0, 0).startswith("fields width and height are 0 x 4")
    assert raw_image_problem("bgra8", 3, 2, 16, 32) is None  # padded rows are allowed


def test_a_compressed_image_needs_data_and_a_known_codec():
    assert compressed_image_problem("jpeg", 1000) is None
    assert compressed_image_problem("rgb8; jpeg compressed bgr8", 1000) is None
    assert compressed_image_problem("png", 0) == "field data is empty"
    assert compressed_image_problem("theora", 10).startswith("field format is 'theora'")


@pytest.mark.parametrize("encoding, pixel", [("rgb8", [200, 10, 20]), ("bgr8", [20, 10, 200]),
                                             ("rgba8", [200, 10, 20, 255]), ("bgra8", [20, 10, 200, 255])])
def test_every_colour_encoding_comes_out_as_rgb8(encoding, pixel):
    images = ros_module("minitask5.ros.images")
    msgs = ros_module("sensor_msgs.msg")
    row = np.array([pixel] * 3, np.uint8).tobytes() + b"\0" * 4  # three pixels and 4 bytes of padding
    msg = msgs.Image(height=2, width=3, encoding=encoding, step=len(row), data=row * 2)
    pixels, problem = images.raw_to_rgb(msg)
    assert problem is None and pixels.shape == (2, 3, 3)
    assert (pixels == [200, 10, 20]).all()


def test_a_truncated_or_undecodable_image_gives_its_problem_not_an_exception():
    images = ros_module("minitask5.ros.images")
    msgs = ros_module("sensor_msgs.msg")
    truncated = msgs.Image(height=480, width=640, encoding="rgb8", step=1920, data=bytes(100))
    assert images.raw_to_rgb(truncated) == (None, "field data holds 100 bytes, but height 480 x step 1920 makes "
                                                  "921600")
    garbage = msgs.CompressedImage(format="jpeg", data=b"not a jpeg at all")
    assert images.compressed_to_rgb(garbage) == (None, "field data could not be decoded as jpeg")
    _, jpeg = cv2.imencode(".jpg", np.full((8, 8, 3), (0, 0, 255), np.uint8))  # OpenCV writes BGR: red
    pixels, problem = images.compressed_to_rgb(msgs.CompressedImage(format="jpeg", data=jpeg.tobytes()))
    assert problem is None and pixels.shape == (8, 8, 3) and pixels[4, 4, 0] > 240 and pixels[4, 4, 2] < 15
