"""`ar4sim image save TOPIC -o x.png`: one picture of a sensor_msgs/msg/Image topic, as a PNG.

Colour images are written as they are (rgb8, bgr8, rgba8, bgra8, mono8, mono16); a depth image
(32FC1 metres) as grey, near white, far dark, out of range black, scaled to the picture's own
nearest and farthest points.
"""

from __future__ import annotations

import argparse
import threading
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ar4sim.cli import _graph

IMAGE_TYPE = "sensor_msgs/msg/Image"
#: Channels and numpy type of each encoding read.
ENCODINGS: dict[str, tuple[int, str]] = {
    "rgb8": (3, "u1"), "bgr8": (3, "u1"), "rgba8": (4, "u1"), "bgra8": (4, "u1"),
    "mono8": (1, "u1"), "mono16": (1, "u2"), "16UC1": (1, "u2"), "32FC1": (1, "f4"),
}


def picture_of(msg: Any) -> NDArray[np.uint8]:
    """Return an Image message as an (h, w, 3) or (h, w, 4) uint8 picture (RGB order)."""
    encoding = str(msg.encoding)
    if encoding not in ENCODINGS:
        raise _graph.CommandFailedError(
            f"image encoding '{encoding}' cannot be written; readable: {', '.join(ENCODINGS)}"
        )
    channels, kind = ENCODINGS[encoding]
    height, width, step = int(msg.height), int(msg.width), int(msg.step)
    dtype = np.dtype(kind).newbyteorder(">" if msg.is_bigendian else "<")
    row = width * channels * dtype.itemsize
    raw = np.asarray(msg.data, dtype=np.uint8).reshape(-1)
    if height == 0 or width == 0 or step < row or raw.size < step * height:
        raise _graph.CommandFailedError(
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


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `image` verb."""
    parser = sub.add_parser("image", help="save pictures of image topics")
    verbs = _graph.add_verb_parsers(parser, "image_verb")
    save = verbs.add_parser("save", help="write the next picture of an Image topic as a PNG")
    save.add_argument("topic", help="a sensor_msgs/msg/Image topic, e.g. /scene_camera/image_raw")
    save.add_argument("-o", "--output", required=True, help="the PNG file to write")
    _graph.add_timeout_argument(save, "the topic and its next picture", default=20.0)
    save.set_defaults(func=_graph.command(_save))


def _save(args: argparse.Namespace) -> int:
    from ar4sim.graph import SingleThreadedExecutor
    from ar4sim.sim.render import RenderError, write_png

    topic = _graph.absolute_name(args.topic)
    with _graph.open_context() as ctx:
        def typed() -> str | None:
            types = {p.type_name for p in ctx.graph.publishers(topic)}
            return next(iter(types)) if types else None

        found = _graph.wait_for_name(
            typed, lambda: list(ctx.graph.topics()), "topic", topic, args.timeout,
            "`ar4sim topic list -t` shows the topics and their types",
        )
        if found != IMAGE_TYPE:
            raise _graph.CommandFailedError(f"{topic} carries {found}, not {IMAGE_TYPE}")
        node = _graph.cli_node(ctx, "image")
        got: list[Any] = []
        arrived = threading.Event()

        def keep(msg: Any) -> None:
            if not got:
                got.append(msg)
                arrived.set()

        node.create_subscription(IMAGE_TYPE, topic, keep, 1)
        executor = SingleThreadedExecutor()
        executor.add_node(node)

        def picture() -> bool | None:
            executor.spin_once(timeout_s=0.05)
            return True if arrived.is_set() else None

        try:
            _graph.wait_until(picture, args.timeout, f"picture on {topic}", poll_s=0.0,
                              notice=f"waiting for a picture on {topic}")
        except _graph.WaitTimeoutError as exc:
            raise _graph.CommandFailedError(
                f"{exc}: its publisher renders only while someone listens; is the world "
                "paused?") from None
        finally:
            executor.shutdown()
    msg = got[0]
    try:
        path = write_png(args.output, picture_of(msg))
    except RenderError as exc:
        raise _graph.CommandFailedError(str(exc)) from exc
    stamp = msg.header.stamp.sec + msg.header.stamp.nanosec / 1e9
    _graph.print_line(f"wrote {path} ({msg.width}x{msg.height} {msg.encoding}, "
                      f"frame '{msg.header.frame_id}', stamp {stamp:.3f} s)")
    return 0
