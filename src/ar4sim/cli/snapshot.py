"""`ar4sim snapshot`: a PNG of the running world, rendered here from its scene service.

The picture is MuJoCo's offscreen rendering (EGL; no display needed) of the model and joint
state that `/world/<name>/scene` gives. The default camera is the world file's GUI camera.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from ar4sim.cli import _graph

if TYPE_CHECKING:
    from ar4sim.sim.render import Camera


def add_picture_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the camera, size, world and timeout arguments a picture or a video takes."""
    view = parser.add_mutually_exclusive_group()
    view.add_argument(
        "--camera",
        metavar="NAME",
        help="a camera of the world (default: the world file's GUI camera)",
    )
    view.add_argument(
        "--pose",
        type=float,
        nargs=6,
        metavar=("X", "Y", "Z", "ROLL", "PITCH", "YAW"),
        help="place the camera at X Y Z (m), turned by ROLL PITCH YAW (rad); it "
        "looks along its x axis, as Gazebo's cameras do",
    )
    parser.add_argument("--width", type=_graph.positive_int, default=1280, help="pixels")
    parser.add_argument("--height", type=_graph.positive_int, default=720, help="pixels")
    parser.add_argument(
        "--world", default=None, help="the world to draw (default: the only one running)"
    )
    _graph.add_timeout_argument(parser, "the world and its answer", 10.0)


def camera_of(args: argparse.Namespace) -> Camera:
    """Return the camera the arguments ask for."""
    from ar4sim.sim.render import CameraPose

    if args.pose is not None:
        return CameraPose.from_xyz_rpy(*args.pose)
    camera: Camera = args.camera
    return camera


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `snapshot` verb."""
    parser = sub.add_parser("snapshot", help="write a PNG of the running world")
    add_picture_arguments(parser)
    parser.add_argument("-o", "--output", required=True, help="the PNG file to write")
    parser.set_defaults(func=_graph.command(_snapshot))


def _snapshot(args: argparse.Namespace) -> int:
    from ar4sim.sim.render import OffscreenRenderer, RenderError, write_png
    from ar4sim.viewer.errors import ViewerError
    from ar4sim.viewer.remote_world import RemoteWorld, choose_world

    timeout = 10.0 if args.timeout is None else float(args.timeout)
    with _graph.open_context() as ctx:
        try:
            name = choose_world(ctx, args.world, timeout)
            world = RemoteWorld(_graph.cli_node(ctx, "snapshot"), name)
            world.refresh(timeout)
            with OffscreenRenderer(world.model, args.width, args.height) as renderer:
                path = write_png(args.output, renderer.render(world.data, camera_of(args)))
        except (ViewerError, RenderError) as exc:
            raise _graph.CommandFailedError(str(exc)) from exc
    _graph.print_line(
        f"wrote {path} ({args.width}x{args.height}, world '{name}' at "
        f"t={world.sim_time_ns / 1e9:.3f} s)"
    )
    return 0
