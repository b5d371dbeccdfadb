"""`ar4sim image save`'s reading of Image messages: encodings, padded rows, depth, bad input."""

from __future__ import annotations

import numpy as np
import pytest

from ar4sim.msgs import default_store
from ar4sim.msgs.images import ImageError, picture_of


def _image(encoding: str, pixels: np.ndarray, step: int | None = None) -> object:
    height, width = pixels.shape[:2]
    raw = np.ascontiguousarray(pixels).view(np.uint8).reshape(height, -1)
    row = raw.shape[1]
    step = step or row
    padded = np.zeros((height, step), np.uint8)
    padded[:, :row] = raw
    return default_store().new("sensor_msgs/msg/Image", height=height, width=width,
                               encoding=encoding, step=step, data=padded.reshape(-1))


def test_colour_encodings_come_out_rgb() -> None:
    rgb = np.array([[[10, 20, 30], [40, 50, 60]]], np.uint8)
    assert picture_of(_image("rgb8", rgb)).tolist() == rgb.tolist()
    assert picture_of(_image("bgr8", rgb[:, :, ::-1].copy())).tolist() == rgb.tolist()
    # Rows padded past their pixels (step 8 for 6 bytes) are cut back to them.
    assert picture_of(_image("rgb8", rgb, step=8)).tolist() == rgb.tolist()
    grey = picture_of(_image("mono8", np.array([[7, 9]], np.uint8)))
    assert grey.shape == (1, 2, 3) and grey[0, 1].tolist() == [9, 9, 9]


def test_depth_is_grey_near_bright_far_dark_nothing_black() -> None:
    metres = np.array([[1.0, 3.0, np.inf]], dtype="<f4")
    picture = picture_of(_image("32FC1", metres))
    assert picture[0, :, 0].tolist() == [255, 55, 0]


def test_bad_images_say_what_is_wrong() -> None:
    with pytest.raises(ImageError, match="encoding 'yuv422' cannot be read; "
                       "readable: rgb8, bgr8"):
        picture_of(_image("yuv422", np.zeros((1, 2, 2), np.uint8)))
    short = default_store().new("sensor_msgs/msg/Image", height=2, width=2, encoding="rgb8",
                                step=6, data=np.zeros(5, np.uint8))
    with pytest.raises(ImageError, match="5 bytes do not hold 2 rows of 2 rgb8"):
        picture_of(short)
