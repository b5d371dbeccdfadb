"""`ar4sim image save TOPIC -o x.png`: one picture of a sensor_msgs/msg/Image topic, as a PNG.

Colour images are written as they are (rgb8, bgr8, rgba8, bgra8, mono8, mono16); a depth image
(32FC1 metres) as grey (`ar4sim.msgs.images` reads the pixels).
"""

from __future__ import annotations

import argparse
import threading
from typing import Any

from ar4sim.cli import _graph
from ar4sim.msgs.images import ImageError, picture_of

IMAGE_TYPE = "sensor_msgs/msg/Image"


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
    with _graph.open_context(needs_store=True) as ctx:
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
    except (ImageError, RenderError) as exc:
        raise _graph.CommandFailedError(str(exc)) from exc
    stamp = msg.header.stamp.sec + msg.header.stamp.nanosec / 1e9
    _graph.print_line(f"wrote {path} ({msg.width}x{msg.height} {msg.encoding}, "
                      f"frame '{msg.header.frame_id}', stamp {stamp:.3f} s)")
    return 0
