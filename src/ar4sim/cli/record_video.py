"""`ar4sim record-video`: an MP4 of the running world, rendered here from its scene service.

The world's state is fetched and drawn as often as drawing allows (at most twice a frame period
of wall time), each drawing stamped with the world's time; frame k of the file is the latest
drawing at or before world time t0 + k/fps (`sim.render_timing`). So the file plays as fast as
the world ran, whether drawing is slower than the frame rate (Mesa on the CPU draws 10-20
pictures a second of the two arms at 640x480: bench/viewer.py; frames repeat) or faster
(drawings are skipped), and whatever the world's real-time factor.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Iterator
from typing import TYPE_CHECKING

from ar4sim.cli import _graph
from ar4sim.cli.snapshot import add_picture_arguments, camera_of, world_to_draw

if TYPE_CHECKING:
    from ar4sim.sim.render import Camera, Image, OffscreenRenderer
    from ar4sim.viewer.remote_world import RemoteWorld


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `record-video` verb."""
    parser = sub.add_parser("record-video", help="write an MP4 of the running world")
    parser.add_argument(
        "--duration",
        type=_graph.positive_float,
        required=True,
        metavar="S",
        help="seconds of world time to record; the file plays that long (at a real-time "
        "factor of 1, about as long in wall time). A world whose clock stands still for "
        "--timeout seconds (default 10) gives no video",
    )
    parser.add_argument(
        "--fps", type=_graph.positive_float, default=30.0, help="frames per second (default: 30)"
    )
    add_picture_arguments(parser)
    parser.set_defaults(width=640, height=480)
    parser.add_argument("-o", "--output", required=True, help="the MP4 file to write")
    parser.set_defaults(func=_graph.command(_record))


class _Drawing:
    """The world's states drawn as they come, each with its world time (ns)."""

    def __init__(self, world: RemoteWorld, width: int, height: int, camera: Camera,
                 poll_period_s: float, still_timeout_s: float) -> None:
        self.world = world
        self.size = (width, height)
        self.chosen = camera
        self.poll_period_s = poll_period_s
        self.still_timeout_s = still_timeout_s
        self.drawn = 0
        self._renderer: OffscreenRenderer | None = None
        self._camera: Camera = None
        self._new_model()

    def _new_model(self) -> None:
        from ar4sim.sim.render import OffscreenRenderer

        self.close()
        self._renderer = OffscreenRenderer(self.world.model, *self.size)
        # The default camera frames the models once, on the first state (and again after a
        # spawn): framed anew for every frame, the picture would zoom as the arms move.
        self._camera = (self._renderer.framing(self.world.data) if self.chosen is None
                        else self.chosen)

    def states(self, timeout_s: float) -> Iterator[tuple[int, Image]]:
        """Yield (world time ns, picture) for each new state, starting with the current one."""
        from ar4sim.viewer.errors import ViewerError

        drawn_ns: int | None = None
        moved_wall = time.monotonic()
        while True:
            polled_wall = time.monotonic()
            now_ns = self.world.sim_time_ns
            if drawn_ns is not None and now_ns < drawn_ns:
                raise ViewerError(f"world '{self.world.name}' went back in time, from "
                                  f"t={drawn_ns / 1e9:.3f} to {now_ns / 1e9:.3f} s (a reset?)")
            if now_ns != drawn_ns:
                assert self._renderer is not None
                image = self._renderer.render(self.world.data, self._camera)
                self.drawn += 1
                drawn_ns, moved_wall = now_ns, time.monotonic()
                yield now_ns, image
            elif time.monotonic() - moved_wall > self.still_timeout_s:
                raise ViewerError(
                    f"world '{self.world.name}' stood still at t={now_ns / 1e9:.3f} s for "
                    f"{self.still_timeout_s:g} s; a video needs the world running (is it "
                    f"paused? `ar4sim service call /world/{self.world.name}/control "
                    "ros_gz_interfaces/srv/ControlWorld \"{world_control: {pause: false}}\"`)"
                )
            delay = polled_wall + self.poll_period_s - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            if self.world.refresh(timeout_s):
                self._new_model()

    def close(self) -> None:
        """Free the renderer's OpenGL context."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


def _record(args: argparse.Namespace) -> int:
    from ar4sim.sim.render import RenderError, VideoWriter
    from ar4sim.sim.render_timing import frames_at_rate
    from ar4sim.sim.world import NS_PER_S
    from ar4sim.viewer.errors import ViewerError
    from ar4sim.viewer.remote_world import RemoteWorld

    if args.width % 2 or args.height % 2:
        raise _graph.UsageError(
            f"an MP4 needs an even width and height, got {args.width}x{args.height}"
        )
    timeout = 10.0 if args.timeout is None else float(args.timeout)
    frames = max(1, round(args.duration * args.fps))
    with _graph.open_context(needs_store=True) as ctx:
        try:
            name = world_to_draw(ctx, args.world, args.timeout)
            world = RemoteWorld(_graph.cli_node(ctx, "record_video"), name)
            world.refresh(timeout)
            start_ns, started_wall = world.sim_time_ns, time.monotonic()
            drawing = _Drawing(world, args.width, args.height, camera_of(args),
                               poll_period_s=0.5 / args.fps, still_timeout_s=timeout)
            try:
                with VideoWriter(args.output, args.width, args.height, args.fps) as video:
                    for _, image in frames_at_rate(drawing.states(timeout), args.fps, frames):
                        video.append(image)
                    wall_s = time.monotonic() - started_wall
            finally:
                drawing.close()
        except (ViewerError, RenderError) as exc:
            raise _graph.CommandFailedError(str(exc)) from exc
    world_s = frames / args.fps
    _graph.print_line(
        f"wrote {args.output} ({frames} frames at {args.fps:g} fps, {args.width}x{args.height}: "
        f"{world_s:.2f} s of world '{name}', t={start_ns / NS_PER_S:.3f} to "
        f"{start_ns / NS_PER_S + world_s:.3f} s, drawn {drawing.drawn} times in {wall_s:.2f} s "
        "of wall time)"
    )
    return 0
