"""Property-based fuzzing (Hypothesis) of every check and conversion of incoming messages.

Random LaserScan, Image, CompressedImage, CameraInfo, OccupancyGrid, Odometry and goal messages:
the only outcomes allowed are a usable value or a named problem, never an exception. Derandomized
(see conftest.py): the same examples on every run.
"""
import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from ros_modules import ros_module

from minitask5.maps import GridMap, grid_layout_problem
from minitask5.perception.camera_model import Intrinsics
from minitask5.perception.image_layout import CHANNELS, compressed_image_problem, raw_image_problem
from minitask5.scan import blind_scan, classify_scan, scan_problem, zero_means_no_return

ANY_FLOAT = st.floats(allow_nan=True, allow_infinity=True, width=32)
RANGE = st.one_of(st.floats(0.0, 10.0, width=32), st.sampled_from([0.0, math.inf, -math.inf, math.nan, -1.0]))
ENCODINGS = st.one_of(st.sampled_from(sorted(CHANNELS)),
                      st.sampled_from(["16UC1", "bayer_rggb8", "", "RGB8", "yuv422"]))
SIZES = st.integers(-2, 40)


# ----------------------------------------------------------------------------- core checks, no ROS

@given(ranges=st.lists(RANGE, max_size=400), angle_min=ANY_FLOAT, angle_max=ANY_FLOAT, increment=ANY_FLOAT,
       range_min=ANY_FLOAT, range_max=ANY_FLOAT, mode=st.sampled_from(["auto", "true", "false"]))
def test_a_scan_is_classified_or_its_problem_named(ranges, angle_min, angle_max, increment, range_min, range_max,
                                                   mode):
    problem = scan_problem(len(ranges), angle_min, angle_max, increment, range_min, range_max)
    if problem is not None:
        assert isinstance(problem, str) and problem
        return
    points = classify_scan(np.array(ranges, dtype=float), angle_min, increment, range_min, range_max,
                           zero_no_return=zero_means_no_return(ranges, mode))
    assert points.hits.shape == (points.hit_ranges.size, 2) and np.isfinite(points.hits).all()
    assert ((points.hit_ranges >= range_min) & (points.hit_ranges <= range_max)).all()
    blind = blind_scan(points, len(ranges))
    assert blind is None or "ranges" in blind


@given(encoding=ENCODINGS, width=SIZES, height=SIZES, step=st.integers(-4, 200), size=st.integers(0, 5000))
def test_a_raw_image_layout_adds_up_or_its_field_is_named(encoding, width, height, step, size):
    problem = raw_image_problem(encoding, width, height, step, size)
    if problem is None:
        rows = np.zeros(size, np.uint8).reshape(height, step)[:, :width * CHANNELS[encoding]]
        assert rows.reshape(height, width, CHANNELS[encoding]).size == width * height * CHANNELS[encoding]
    else:
        assert problem.startswith(("field", "fields"))


@given(image_format=st.text(max_size=30), size=st.integers(0, 100))
def test_a_compressed_image_is_named_before_decoding(image_format, size):
    problem = compressed_image_problem(image_format, size)
    assert problem is None or problem.startswith("field")


@given(k=st.lists(ANY_FLOAT, min_size=0, max_size=12), width=st.integers(-5, 5000), height=st.integers(-5, 5000),
       to_width=st.integers(1, 2000), to_height=st.integers(1, 2000))
def test_camera_info_gives_a_camera_model_or_its_field_is_named(k, width, height, to_width, to_height):
    problem = Intrinsics.problem_with(k, width, height)
    if problem is not None:
        assert problem.startswith(("field", "fields"))
        return
    camera = Intrinsics.from_k(k, width, height).scaled_to(to_width, to_height)
    assert camera.fx > 0 and camera.fy > 0 and math.isfinite(camera.cx) and math.isfinite(camera.cy)


@given(width=SIZES, height=SIZES, size=st.integers(0, 1700), resolution=ANY_FLOAT, x=ANY_FLOAT, y=ANY_FLOAT,
       yaw=ANY_FLOAT)
def test_an_occupancy_grid_layout_adds_up_or_its_field_is_named(width, height, size, resolution, x, y, yaw):
    problem = grid_layout_problem(width, height, size, resolution, x, y, yaw)
    if problem is not None:
        assert problem.startswith(("field", "fields"))
        return
    grid = GridMap(np.zeros(size, np.int8).reshape(height, width), resolution, (x, y))
    assert grid.value_at(x, y) in (0, -1)


# ----------------------------------------------------------------------------- ROS messages

@st.composite
def laser_scans(draw):
    msgs = ros_module("sensor_msgs.msg")
    scan = msgs.LaserScan()
    scan.angle_min, scan.angle_max, scan.angle_increment = draw(ANY_FLOAT), draw(ANY_FLOAT), draw(ANY_FLOAT)
    scan.range_min, scan.range_max = draw(ANY_FLOAT), draw(ANY_FLOAT)
    scan.ranges = draw(st.lists(RANGE, max_size=400))
    if draw(st.booleans()):  # often well laid out, so that the classification runs too
        scan.angle_min, scan.range_min, scan.range_max = 0.0, 0.12, 3.5
        scan.angle_increment = 2 * math.pi / max(len(scan.ranges), 1)
        scan.angle_max = scan.angle_increment * (len(scan.ranges) - 1)
    return scan


@given(scan=laser_scans(), mode=st.sampled_from(["auto", "true", "false"]))
def test_every_laser_scan_message_is_usable_or_named(scan, mode):
    conversions = ros_module("minitask5.ros.conversions")
    points, problem = conversions.classify_laser_scan(scan, mode)
    assert (points is None) != (problem is None)
    if points is not None:
        assert np.isfinite(points.hits).all()


@st.composite
def raw_images(draw):
    msgs = ros_module("sensor_msgs.msg")
    encoding = draw(ENCODINGS)
    width, height = draw(st.integers(0, 12)), draw(st.integers(0, 12))
    step = draw(st.sampled_from([width * CHANNELS.get(encoding, 3), width * CHANNELS.get(encoding, 3) + 3, 0, 7]))
    size = draw(st.sampled_from([step * height, max(step * height - 1, 0), 100, 0]))
    return msgs.Image(height=height, width=width, encoding=encoding, step=step, is_bigendian=draw(st.booleans()),
                      data=bytes(draw(st.binary(min_size=size, max_size=size))))


@given(image=raw_images())
def test_every_image_message_gives_rgb8_pixels_or_a_named_field(image):
    images = ros_module("minitask5.ros.images")
    pixels, problem = images.raw_to_rgb(image)
    assert (pixels is None) != (problem is None)
    if pixels is not None:
        assert pixels.shape == (image.height, image.width, 3) and pixels.dtype == np.uint8


@given(data=st.binary(max_size=300), image_format=st.sampled_from(["jpeg", "png", "rgb8; jpeg compressed bgr8", "",
                                                                  "theora"]), valid=st.booleans())
def test_every_compressed_image_message_decodes_or_is_named(data, image_format, valid):
    import cv2

    images = ros_module("minitask5.ros.images")
    msgs = ros_module("sensor_msgs.msg")
    if valid:  # a real JPEG with random bytes after it
        data = cv2.imencode(".jpg", np.full((4, 5, 3), 90, np.uint8))[1].tobytes() + data
    pixels, problem = images.compressed_to_rgb(msgs.CompressedImage(format=image_format, data=data))
    assert (pixels is None) != (problem is None)
    if pixels is not None:
        assert pixels.ndim == 3 and pixels.shape[2] == 3


@given(width=st.integers(-1, 30), height=st.integers(-1, 30), size=st.integers(0, 900), resolution=ANY_FLOAT,
       origin=st.tuples(ANY_FLOAT, ANY_FLOAT), quaternion=st.tuples(ANY_FLOAT, ANY_FLOAT, ANY_FLOAT, ANY_FLOAT))
def test_every_occupancy_grid_message_is_read_or_named(width, height, size, resolution, origin, quaternion):
    conversions = ros_module("minitask5.ros.conversions")
    nav = ros_module("nav_msgs.msg")
    msg = nav.OccupancyGrid()
    msg.info.width, msg.info.height, msg.info.resolution = max(width, 0), max(height, 0), resolution
    msg.info.origin.position.x, msg.info.origin.position.y = origin
    (msg.info.origin.orientation.x, msg.info.origin.orientation.y, msg.info.origin.orientation.z,
     msg.info.origin.orientation.w) = quaternion
    msg.data = [0] * size
    problem = conversions.occupancy_grid_problem(msg)
    if problem is None:
        grid = conversions.occupancy_grid_to_grid(msg)
        assert grid.data.shape == (msg.info.height, msg.info.width)
    else:
        assert problem.startswith(("field", "fields"))


@given(position=st.tuples(ANY_FLOAT, ANY_FLOAT, ANY_FLOAT),
       quaternion=st.tuples(ANY_FLOAT, ANY_FLOAT, ANY_FLOAT, ANY_FLOAT))
def test_every_odometry_or_goal_pose_is_a_planar_pose_or_named(position, quaternion):
    conversions = ros_module("minitask5.ros.conversions")
    tf_utils = ros_module("minitask5.ros.tf_utils")
    nav = ros_module("nav_msgs.msg")
    odom = nav.Odometry()
    p, q = odom.pose.pose.position, odom.pose.pose.orientation
    p.x, p.y, p.z = position
    q.x, q.y, q.z, q.w = quaternion
    problem = conversions.pose_problem(odom.pose.pose)
    if problem is None:
        assert all(math.isfinite(v) for v in tf_utils.pose2_of(odom.pose.pose))
    else:
        assert problem.startswith("field pose.")
