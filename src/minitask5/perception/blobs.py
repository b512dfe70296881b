"""Colour blobs: HSV thresholds per class, morphological clean-up, connected components.

OpenCV's HSV scale: hue 0..180 (red wraps around 0), saturation and value 0..255. A class
may have several hue bands (red: both ends of the circle). Every blob carries its area,
centroid, bounding box and bottom edge in pixels. Blobs smaller than ``min_area_fraction``
of the image, or too flat or too hollow to be a standing object (floor markings), are
dropped; several objects in view are several blobs (``one_per_class`` gives the original design's
single centroid per colour mask instead, for comparison).

Known false-positive sources the defaults reject: brick and wood walls (orange-red hue and
lower saturation), yellow objects, red markings on the floor (flat, hollow, or wide and cut
by the bottom edge) and speckle noise. The blue postbox is blue: telling it from a tile is the tile projector's job.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

import cv2
import numpy as np

HueBand = Tuple[int, int]


@dataclass(frozen=True)
class ColorClass:
    """Thresholds of one colour class: hue bands (0..180), minimum saturation and value (0..255)."""

    hue_bands: Tuple[HueBand, ...]
    min_saturation: int
    min_value: int


DEFAULT_CLASSES: Dict[str, ColorClass] = {
    "red": ColorClass(((0, 5), (172, 180)), min_saturation=180, min_value=40),
    "green": ColorClass(((45, 80),), min_saturation=120, min_value=40),
    "blue": ColorClass(((105, 130),), min_saturation=150, min_value=40),
}


@dataclass(frozen=True)
class BlobConfig:
    """Clean-up and acceptance of blobs; areas as fractions of the image, shapes as ratios."""

    classes: Dict[str, ColorClass] = field(default_factory=lambda: dict(DEFAULT_CLASSES))
    min_area_fraction: float = 0.0008  # of the image: about 250 px at 640x480
    kernel_fraction: float = 0.006  # morphology kernel side as a fraction of the image width (odd, >= 3 px)
    min_fill: float = 0.5  # area / bounding-box area: hollow strokes (floor markings) fall below
    min_aspect: float = 0.3  # height / width: flat shapes (floor markings) fall below
    standing_classes: Tuple[str, ...] = ("red", "green")  # classes held to the fill and aspect rules
    one_per_class: bool = False  # True: the original design's one centroid per colour mask, no clean-up or shape rules


@dataclass(frozen=True)
class Blob:
    """One connected region of a class: pixel area, centroid (u, v), box (x, y, w, h), bottom row."""

    cls: str
    area: int
    centroid: Tuple[float, float]
    bbox: Tuple[int, int, int, int]

    @property
    def bottom(self) -> int:
        """Image row (px) of the blob's lowest pixel: where a standing object meets the floor."""
        return self.bbox[1] + self.bbox[3] - 1

    @property
    def left(self) -> int:
        return self.bbox[0]

    @property
    def right(self) -> int:
        return self.bbox[0] + self.bbox[2] - 1


def class_mask(hsv: np.ndarray, color: ColorClass) -> np.ndarray:
    """uint8 mask (255 = in class) of an HSV image."""
    mask: Optional[np.ndarray] = None
    for low, high in color.hue_bands:
        band = cv2.inRange(hsv, (low, color.min_saturation, color.min_value), (high, 255, 255))
        mask = band if mask is None else cv2.bitwise_or(mask, band)
    return np.zeros(hsv.shape[:2], dtype=np.uint8) if mask is None else mask


def _kernel(width: int, config: BlobConfig) -> np.ndarray:
    side = max(3, int(round(width * config.kernel_fraction)) | 1)
    return cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (side, side))


def _opens_to_nothing_without_squares(kernel: np.ndarray) -> bool:
    """Whether an opening by ``kernel`` leaves nothing of a mask holding no 2 x 2 square of pixels: the kernel's
    middle 3 x 3 is full (then, at any pixel of an image, the part of the kernel inside the image holds one).
    Every 2 x 2 square holds a pixel of image[::2, ::2], so a class with none there has no blob."""
    middle = kernel.shape[0] // 2
    return bool(kernel[middle - 1:middle + 2, middle - 1:middle + 2].all())


def _could_stand(x: int, y: int, w: int, h: int, area: int, image_height: int, config: BlobConfig) -> bool:
    """Whether a blob's shape fits a standing object rather than a marking on the floor."""
    if area / float(w * h) < config.min_fill or h / float(w) < config.min_aspect:
        return False
    cut_by_bottom = y + h >= image_height
    return not (cut_by_bottom and h < w)  # a floor marking running out of the view at the bottom


def mask_centroid(name: str, mask: np.ndarray) -> Blob:
    """The whole mask as one blob: its pixel count, the centroid from image moments (px), its bounding box.

    This is how the original design saw colour: two objects in view pull the centroid between them.
    """
    moments = cv2.moments(mask, binaryImage=True)
    centroid = (moments["m10"] / moments["m00"], moments["m01"] / moments["m00"])
    x, y, w, h = cv2.boundingRect(mask)
    return Blob(name, int(moments["m00"]), centroid, (x, y, w, h))


def to_hsv(image: np.ndarray, encoding: str = "rgb8") -> np.ndarray:
    """OpenCV's 8-bit HSV (hue 0-179) of an rgb8 or bgr8 image (H, W, 3)."""
    if image.ndim != 3 or image.shape[2] != 3:
        raise ValueError(f"expected an image of shape (H, W, 3), got {image.shape}")
    return cv2.cvtColor(image, cv2.COLOR_RGB2HSV if encoding == "rgb8" else cv2.COLOR_BGR2HSV)


def every_nth_pixel(image: np.ndarray, step: int) -> np.ndarray:
    """``image[::step, ::step]`` as a contiguous array (OpenCV's nearest-pixel shrinking by a whole factor gives the
    same pixels several times faster than numpy's copy of the strided view, where the sides are multiples of
    ``step`` and the image is contiguous)."""
    height, width = image.shape[:2]
    if height % step or width % step or not image.flags.c_contiguous:
        return np.ascontiguousarray(image[::step, ::step])
    return cv2.resize(image, (width // step, height // step), interpolation=cv2.INTER_NEAREST)


def _region_round(coarse_mask: np.ndarray, kernel: np.ndarray, width: int, height: int) -> Tuple[int, int, int, int]:
    """(x0, y0, x1, y1) px of the image round the pixels of ``coarse_mask`` (a class mask of image[::2, ::2]) outside
    which the clean-up leaves nothing. A pixel kept by the opening lies in a kernel inside the mask, which holds a
    coarse pixel, and the closing reaches a kernel's radius further: a margin of 4 radii + 3 px also keeps the
    morphology's border (taken as in the mask by the erosions) out of reach of all that (the same result, byte for
    byte, as on the whole image)."""
    x, y, w, h = cv2.boundingRect(coarse_mask)
    margin = 4 * (kernel.shape[0] // 2) + 3
    return (max(0, 2 * x - margin), max(0, 2 * y - margin), min(width, 2 * (x + w - 1) + 1 + margin),
            min(height, 2 * (y + h - 1) + 1 + margin))


def detect_blobs(image: np.ndarray, config: BlobConfig = BlobConfig(), encoding: str = "rgb8",
                 classes: Sequence[str] = (), hsv: Optional[np.ndarray] = None,
                 coarse_hsv: Optional[np.ndarray] = None) -> List[Blob]:
    """Blobs of every class (or only ``classes``) in an rgb8 or bgr8 image (H, W, 3), largest first.
    ``hsv``: the image's :func:`to_hsv`, when the caller has it already; ``coarse_hsv``: that of
    ``image[::2, ::2]``, which tells the classes with no blob at a quarter of the cost and where the others'
    may be (the full-size HSV and masks are then made only there)."""
    height, width = image.shape[:2]
    min_area = max(config.min_area_fraction * height * width, 1.0)
    kernel = _kernel(width, config)
    use_coarse = coarse_hsv is not None and not config.one_per_class and _opens_to_nothing_without_squares(kernel)
    if hsv is None and not use_coarse:
        hsv = to_hsv(image, encoding)  # every class's mask is made over the whole image: convert it once
    blobs: List[Blob] = []
    for name, color in config.classes.items():
        if classes and name not in classes:
            continue
        region = (0, 0, width, height)
        if use_coarse:
            coarse_mask = class_mask(coarse_hsv, color)
            if not coarse_mask.any():
                continue  # no 2 x 2 square of the class anywhere: no blob
            region = _region_round(coarse_mask, kernel, width, height)
        x0, y0, x1, y1 = region
        mask = class_mask(hsv[y0:y1, x0:x1] if hsv is not None else to_hsv(image[y0:y1, x0:x1], encoding), color)
        if cv2.countNonZero(mask) < min_area and region != (0, 0, width, height):
            x0 = y0 = 0  # the count over the whole image decides whether to clean up, as without the region
            if hsv is None:
                hsv = to_hsv(image, encoding)
            mask = class_mask(hsv, color)
        if cv2.countNonZero(mask) < min_area:
            continue  # nothing of this class big enough: skip the clean-up and labelling
        if config.one_per_class:
            blobs.append(mask_centroid(name, mask))
            continue
        blobs.extend(_cleaned_blobs(name, mask, (x0, y0), kernel, min_area, height, config))
    blobs.sort(key=lambda b: -b.area)
    return blobs


def _cleaned_blobs(name: str, mask: np.ndarray, offset: Tuple[int, int], kernel: np.ndarray, min_area: float,
                   image_height: int, config: BlobConfig) -> List[Blob]:
    """The blobs of one class's ``mask`` (a part of the image whose top left corner is at ``offset`` px) after an
    opening and a closing by ``kernel``: large enough, and of a standing object's shape for standing classes."""
    mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, kernel)
    mask = cv2.morphologyEx(mask, cv2.MORPH_CLOSE, kernel)
    bx, by, roi_w, roi_h = cv2.boundingRect(mask)  # label only the region that holds the class
    if roi_w == 0:
        return []
    count, _, stats, centroids = cv2.connectedComponentsWithStats(mask[by:by + roi_h, bx:bx + roi_w], connectivity=8)
    x_shift, y_shift = offset[0] + bx, offset[1] + by
    stats[:, 0] += x_shift
    stats[:, 1] += y_shift
    centroids += (x_shift, y_shift)
    blobs = []
    for i in range(1, count):
        x, y, w, h, area = (int(v) for v in stats[i])
        if area < min_area:
            continue
        if name in config.standing_classes and not _could_stand(x, y, w, h, area, image_height, config):
            continue
        blobs.append(Blob(name, area, (float(centroids[i][0]), float(centroids[i][1])), (x, y, w, h)))
    return blobs
