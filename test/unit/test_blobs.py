"""Colour blobs on real Gazebo frames (shared/realdata), synthetic images and simulator renders."""
from pathlib import Path

import cv2
import numpy as np
import pytest

from minitask5.perception.blobs import BlobConfig, detect_blobs, every_nth_pixel, to_hsv
from minitask5.sim.camera import CameraConfig
from minitask5.sim.simulator import SimConfig, Simulator
from minitask5.world import open_world

IMAGES = Path(__file__).resolve().parents[1] / "data" / "images"

# file: {class: [expected box (x0, x1, y0, y1), ...]} from shared/realdata/README.md (+ test/data/images/README.md)
EXPECTED = {
    "gazebo_large_red_cylinder.jpg": {"red": [(577, 1214, 0, 1012)]},
    "gazebo_darkred_cylinder_left.jpg": {"red": [(0, 550, 326, 720)]},
    "gazebo_tiny_far_red_cylinder.jpg": {"red": [(760, 867, 461, 500)]},
    "gazebo_yellow_cylinder_red_floor_mark.jpg": {},
    "gazebo_green_behind_wall_small_blue.jpg": {"green": [(1291, 1826, 142, 343)], "blue": [(746, 878, 443, 486)]},
    "gazebo_navy_blue_cylinder.jpg": {"blue": [(1081, 1569, 156, 842)]},
    "gazebo_far_green_and_blue.jpg": {"green": [(1281, 1490, 382, 457)], "blue": [(884, 988, 456, 491)]},
    "gazebo_green_cut_at_edge.jpg": {"green": [(1611, 1919, 269, 404)], "red": [(0, 46, 412, 470)]},
    "gazebo_comp4034_green_box.png": {"green": [(264, 549, 0, 252)]},
}
SLACK = 12  # px: the boxes were read off by eye


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_real_gazebo_frames_give_the_expected_blobs_in_their_boxes(name):
    image = cv2.imread(str(IMAGES / name))
    assert image is not None
    blobs = detect_blobs(image, encoding="bgr8")
    for cls in ("red", "green", "blue"):
        found = [b for b in blobs if b.cls == cls]
        boxes = EXPECTED[name].get(cls, [])
        assert len(found) == len(boxes), f"{name}: {cls} blobs {[b.bbox for b in found]}"
        for blob, (x0, x1, y0, y1) in zip(sorted(found, key=lambda b: b.centroid[0]), sorted(boxes)):
            assert x0 - SLACK <= blob.left and blob.right <= x1 + SLACK, (name, blob.bbox)
            assert y0 - SLACK <= blob.bbox[1] and blob.bottom <= y1 + SLACK, (name, blob.bbox)


def synthetic(width=640, height=480, seed=0):
    rng = np.random.default_rng(seed)
    image = np.full((height, width, 3), 180, np.uint8)
    image[:200] = (140, 69, 51)  # a brick-coloured wall across the top (RGB)
    image[150:300, 100:160] = (204, 12, 12)  # red cylinder
    image[180:280, 400:470] = (0, 178, 0)  # green box
    image[320:330, 500:520] = (204, 12, 12)  # a speck: below the minimum area
    noise = rng.normal(0, 8, image.shape)
    return np.clip(image + noise, 0, 255).astype(np.uint8)


def test_two_objects_on_a_noisy_brick_background_are_two_blobs_with_their_geometry():
    blobs = detect_blobs(synthetic())
    assert sorted(b.cls for b in blobs) == ["green", "red"]
    red = next(b for b in blobs if b.cls == "red")
    assert red.centroid == pytest.approx((129.5, 224.5), abs=2.0)
    assert red.bbox == pytest.approx((100, 150, 60, 150), abs=3)
    assert red.bottom == pytest.approx(299, abs=2) and red.area == pytest.approx(9000, rel=0.1)


def test_two_red_objects_in_one_image_are_two_blobs():
    image = synthetic()
    image[150:300, 250:300] = (204, 12, 12)
    reds = [b for b in detect_blobs(image) if b.cls == "red"]
    assert len(reds) == 2 and reds[0].centroid[0] != reds[1].centroid[0]


def test_bgr_and_rgb_encodings_agree_and_bad_shapes_are_refused():
    rgb = synthetic()
    assert [b.bbox for b in detect_blobs(rgb)] == [b.bbox for b in detect_blobs(rgb[..., ::-1].copy(), encoding="bgr8")]
    with pytest.raises(ValueError, match=r"shape \(H, W, 3\)"):
        detect_blobs(np.zeros((10, 10), np.uint8))


VIEWS = [(-1.5, 4.2, -1.5708), (-1.5, 0.0, -1.5708), (0.9, 1.35, -1.45), (2.0, -2.0, 0.0), (5.0, 0.0, 1.57),
         (5.0, 3.0, -1.57), (2.5, -3.8, 3.14), (-0.5, -1.0, -0.6), (3.0, 0.9, 2.0), (1.5, 3.5, 0.0),
         (2.0, 0.2, 0.0), (1.0, 1.2, -1.57)]


@pytest.mark.parametrize("lighting", [0.0, 0.3])
def test_simulated_training_world_walls_and_postbox_give_no_target_blobs(lighting):
    world = open_world("comp4034_training")
    sim = Simulator(world, SimConfig(camera=CameraConfig(noise_std=4.0, lighting_variation=lighting), seed=3))
    targets = np.array([o.center for o in world.objects])
    seen = {"red": 0, "green": 0, "blue": 0}
    for x, y, yaw in VIEWS:
        sim.body.x, sim.body.y, sim.body.yaw = x, y, yaw
        for blob in detect_blobs(sim.image()):
            seen[blob.cls] += 1
            if blob.cls == "blue":
                continue
            # a red/green blob must be a real target in front of the camera
            bearing = np.arctan2(targets[:, 1] - y, targets[:, 0] - x) - yaw
            in_view = np.abs(np.arctan2(np.sin(bearing), np.cos(bearing))) < 0.6
            kinds = [o.kind for o, seen in zip(world.objects, in_view) if seen]
            assert blob.cls in kinds, f"view {(x, y, yaw)}: a {blob.cls} blob with no {blob.cls} target in view"
    assert seen["red"] >= 2 and seen["green"] >= 2 and seen["blue"] >= 1  # the targets and tiles are seen


def test_minimum_area_scales_with_the_image():
    image = synthetic()
    small = cv2.resize(image, (320, 240), interpolation=cv2.INTER_AREA)
    assert sorted(b.cls for b in detect_blobs(small)) == ["green", "red"]
    assert detect_blobs(image, BlobConfig(min_area_fraction=0.05)) == []


def test_one_blob_per_class_puts_one_centroid_between_two_objects_as_the_original_design_did():
    image = synthetic()
    image[150:300, 250:300] = (204, 12, 12)  # a second red object right of the first
    separate = [b for b in detect_blobs(image) if b.cls == "red"]
    merged = [b for b in detect_blobs(image, BlobConfig(one_per_class=True)) if b.cls == "red"]
    assert len(separate) == 2 and len(merged) == 1
    left, right = sorted(b.centroid[0] for b in separate)
    assert left < merged[0].centroid[0] < right  # pulled between the two, on neither
    speck = 200  # px: too small for a blob, but it is in the mask, as are stray wall pixels the clean-up removes
    assert merged[0].area >= sum(b.area for b in separate) + speck
    x, y, w, h = merged[0].bbox
    assert x + w >= 517 and y + h >= 327  # the speck widens it


def scattered_shapes(rng, height=480, width=640):
    """An image of grey floor with filled boxes and ellipses, thin lines and specks in the class colours and a brick
    red, some cut by the image's edges."""
    colours = [(200, 10, 10), (20, 180, 30), (10, 20, 200), (120, 60, 40)]
    image = np.full((height, width, 3), 170, np.uint8)
    for _ in range(int(rng.integers(0, 12))):
        colour = colours[int(rng.integers(0, 4))]
        kind = int(rng.integers(0, 4))
        x, y = int(rng.integers(-20, width)), int(rng.integers(-20, height))
        if kind == 0:
            cv2.rectangle(image, (x, y), (x + int(rng.integers(1, 60)), y + int(rng.integers(1, 90))), colour, -1)
        elif kind == 1:
            cv2.ellipse(image, (x, y), (int(rng.integers(1, 30)), int(rng.integers(1, 40))), 0, 0, 360, colour, -1)
        elif kind == 2:
            end = (x + int(rng.integers(-80, 80)), y + int(rng.integers(-80, 80)))
            cv2.line(image, (x, y), end, colour, int(rng.integers(1, 4)))
        else:
            count = int(rng.integers(1, 400))
            image[rng.integers(0, height, count), rng.integers(0, width, count)] = colour
    return image


def test_the_coarse_image_gives_the_blobs_of_the_whole_one():
    """detect_blobs with the HSV of every other pixel skips classes and crops to where a class may be: the blobs,
    areas and centroids are those of the whole image, on scattered shapes (small ones near the area threshold and
    the clean-up's kernel) and on the real Gazebo frames."""
    rng = np.random.default_rng(11)
    images = [scattered_shapes(rng) for _ in range(300)] + [cv2.imread(str(IMAGES / name))[:, :, ::-1].copy()
                                                            for name in sorted(EXPECTED)]
    found = 0
    for image in images:
        coarse = to_hsv(every_nth_pixel(image, 2))
        assert np.array_equal(every_nth_pixel(image, 2), image[::2, ::2])
        for config in (BlobConfig(), BlobConfig(min_area_fraction=0.0001)):
            whole = detect_blobs(image, config)
            assert detect_blobs(image, config, coarse_hsv=coarse) == whole
            found += len(whole)
    assert found > 300  # the shapes make blobs, not only misses
