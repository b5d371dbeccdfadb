"""sensor_msgs/msg/Image as pixels: the one reading of an image's bytes that every user shares.

`ar4sim image save` writes what it gives as a PNG; datasets encode it into their videos. Colour
encodings come back as they are, in RGB order (rgb8, bgr8, rgba8, bgra8, mono8, mono16); a depth
image (32FC1 metres) as grey, near white, far dark, out of range black, scaled to the picture's
own nearest and farthest points.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ar4sim.msgs.errors import MessageError

#: Channels and numpy type of each encoding read.
ENCODINGS: dict[str, tuple[int, str]] = {
    "rgb8": (3, "u1"), "bgr8": (3, "u1"), "rgba8": (4, "u1"), "bgra8": (4, "u1"),
    "mono8": (1, "u1"), "mono16": (1, "u2"), "16UC1": (1, "u2"), "32FC1": (1, "f4"),
}
#: The encodings that are colour pictures (not depth or raw 16-bit values).
COLOUR_ENCODINGS = ("rgb8", "bgr8", "rgba8", "bgra8", "mono8")


class ImageError(MessageError, ValueError):
    """An Image message whose encoding is not read here, or whose bytes do not hold its pixels."""


def picture_of(msg: Any) -> NDArray[np.uint8]:
    """Return an Image message as an (h, w, 3) or (h, w, 4) uint8 picture (RGB order)."""
    encoding = str(msg.encoding)
    if encoding not in ENCODINGS:
        raise ImageError(
            f"image encoding '{encoding}' cannot be read; readable: {', '.join(ENCODINGS)}"
        )
    channels, kind = ENCODINGS[encoding]
    height, width, step = int(msg.height), int(msg.width), int(msg.step)
    dtype = np.dtype(kind).newbyteorder(">" if msg.is_bigendian else "<")
    row = width * channels * dtype.itemsize
    raw = np.asarray(msg.data, dtype=np.uint8).reshape(-1)
    if height == 0 or width == 0 or step < row or raw.size < step * height:
        raise ImageError(
            f"the image's {raw.size} bytes do not hold {height} rows of {width} {encoding} "
            f"pixels (step {step})"
        )
    # Rows may be padded past their pixels: `step` is the row's length in bytes.
    rows = raw[: step * height].reshape(height, step)[:, :row]
    values = np.ascontiguousarray(rows).view(dtype).reshape(height, width, channels)
    if encoding in ("bgr8", "bgra8"):
        values = values[:, :, [2, 1, 0, *([3] if channels == 4 else [])]]
    if kind == "u1":
        picture = values.astype(np.uint8)
    elif kind == "u2":
        picture = (values >> 8).astype(np.uint8)
    else:
        picture = _depth_grey(values[:, :, 0])[:, :, None]
    if picture.shape[2] == 1:
        picture = np.repeat(picture, 3, axis=2)
    return np.ascontiguousarray(picture)


def rgb_of(msg: Any) -> NDArray[np.uint8]:
    """Return a colour Image message as (h, w, 3) uint8 RGB (alpha dropped); ImageError else."""
    if msg.encoding not in COLOUR_ENCODINGS:
        raise ImageError(f"image encoding {msg.encoding!r} is not a colour picture; use one of "
                         f"{', '.join(COLOUR_ENCODINGS)}")
    return np.ascontiguousarray(picture_of(msg)[:, :, :3])


def _depth_grey(metres: NDArray[Any]) -> NDArray[np.uint8]:
    seen = np.isfinite(metres) & (metres > 0)
    grey = np.zeros(metres.shape, dtype=np.uint8)
    if not seen.any():
        return grey
    near, far = float(metres[seen].min()), float(metres[seen].max())
    span = far - near if far > near else 1.0
    # Near is bright; the farthest point seen stays visible (55), unlike nothing at all (0).
    grey[seen] = np.rint(255 - 200 * (metres[seen] - near) / span).astype(np.uint8)
    return grey
