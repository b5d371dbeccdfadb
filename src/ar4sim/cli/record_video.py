"""`ar4sim record-video`: an MP4 of the running world, rendered here from its scene service.

Every 1/fps wall seconds the world's joint state is fetched and drawn; the file plays at the
pace the world ran. Where drawing is slower than the frame rate (Mesa on the CPU draws about
10 frames a second of the two arms at 640x480: bench/viewer.py), a late frame shows the newest
state, so the video keeps its length and shows fewer distinct states.
"""

from __future__ import annotations

import argparse
import time

from ar4sim.cli import _graph
from ar4sim.cli.snapshot import add_picture_arguments, camera_of


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `record-video` verb."""
    parser = sub.add_parser("record-video", help="write an MP4 of the running world")
    parser.add_argument(
        "--duration",
        type=_graph.positive_float,
        required=True,
        metavar="S",
        help="seconds of wall time to record",
    )
    parser.add_argument(
        "--fps", type=_graph.positive_float, default=30.0, help="frames per second (default: 30)"
    )
    add_picture_arguments(parser)
    parser.set_defaults(width=640, height=480)
    parser.add_argument("-o", "--output", required=True, help="the MP4 file to write")
    parser.set_defaults(func=_graph.command(_record))


def _record(args: argparse.Namespace) -> int:
    from ar4sim.sim.render import OffscreenRenderer, RenderError, VideoWriter
    from ar4sim.viewer.errors import ViewerError
    from ar4sim.viewer.remote_world import RemoteWorld, choose_world

    if args.width % 2 or args.height % 2:
        raise _graph.UsageError(
            f"an MP4 needs an even width and height, got {args.width}x{args.height}"
        )
    timeout = 10.0 if args.timeout is None else float(args.timeout)
    camera = camera_of(args)
    frames = max(1, round(args.duration * args.fps))
    with _graph.open_context() as ctx:
        try:
            name = choose_world(ctx, args.world, timeout)
            world = RemoteWorld(_graph.cli_node(ctx, "record_video"), name)
            world.refresh(timeout)
            start_ns = world.sim_time_ns
            renderer = OffscreenRenderer(world.model, args.width, args.height)
            try:
                with VideoWriter(args.output, args.width, args.height, args.fps) as video:
                    t0 = time.monotonic()
                    for index in range(frames):
                        # Frame `index` shows the world at t0 + index/fps; a late frame is
                        # drawn from the newest state rather than skipped, so the file keeps
                        # its length.
                        delay = t0 + index / args.fps - time.monotonic()
                        if delay > 0:
                            time.sleep(delay)
                        if world.refresh(timeout):
                            renderer.close()
                            renderer = OffscreenRenderer(world.model, args.width, args.height)
                        video.append(renderer.render(world.data, camera))
            finally:
                renderer.close()
        except (ViewerError, RenderError) as exc:
            raise _graph.CommandFailedError(str(exc)) from exc
    seconds = (world.sim_time_ns - start_ns) / 1e9
    _graph.print_line(
        f"wrote {args.output} ({frames} frames at {args.fps:g} fps, "
        f"{args.width}x{args.height}, {seconds:.2f} s of world '{name}')"
    )
    return 0
