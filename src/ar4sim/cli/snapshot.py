"""`ar4sim snapshot`: a PNG of the running world, rendered here from its scene service.

The picture is MuJoCo's offscreen rendering (EGL; no display needed) of the model and joint
state that `/world/<name>/scene` gives. The default camera frames every model of the world
(`sim.render_framing`); the world file's GUI camera, placed for Gazebo's window, is `--camera gui`.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from ar4sim.cli import _graph

if TYPE_CHECKING:
    from ar4sim.graph import Context
    from ar4sim.sim.render import Camera


ANSWER_TIMEOUT_S = 10.0
"""How long the world's scene service may take to answer, where --timeout does not say."""

_START_WORLD = "ar4sim launch annin_ar4_multi_arm gazebo.launch.py"


def add_picture_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the camera, size, world and timeout arguments a picture or a video takes."""
    view = parser.add_mutually_exclusive_group()
    view.add_argument(
        "--camera",
        metavar="NAME",
        help="a camera of the world, e.g. 'gui', the world file's GUI camera (default: every "
        "model of the world, whole, seen from the front right and above)",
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
    _graph.add_timeout_argument(
        parser,
        "the world and its answer",
        shown=f"default: {_graph.DISCOVERY_WAIT_S:g} for the world to appear, then"
        f" {ANSWER_TIMEOUT_S:g} for its answer",
    )


def world_to_draw(ctx: Context, name: str | None, timeout_s: float | None) -> str:
    """Return the world to draw: `name`, else the only one running; fail saying how to start one.

    Waits `timeout_s` (None: the discovery time) for it to appear; which one to draw when several
    run is remote_world.choose_world's to say.
    """
    from ar4sim.viewer.remote_world import choose_world, world_names

    def present() -> bool | None:
        names = world_names(ctx)
        return True if (name in names if name is not None else names) else None

    wanted = "a running world" if name is None else f"world '{name}'"
    try:
        _graph.wait_until(
            present,
            _graph.DISCOVERY_WAIT_S if timeout_s is None else timeout_s,
            wanted,
            notice=f"waiting for {wanted}",
        )
    except _graph.WaitTimeoutError:
        raise _graph.CommandFailedError(
            _no_world_text(name, world_names(ctx), ctx.domain_id)
        ) from None
    return choose_world(ctx, name)


def _no_world_text(name: str | None, running: list[str], domain_id: int) -> str:
    """Return the error for a world that is not there: what runs instead, and what to do."""
    if name is not None and running:
        close = _graph.close_names(name, running) or running
        return (
            f"world '{name}' is not running; running: {', '.join(running)}"
            f" (pass --world {close[0]} to draw that one)"
        )
    missing = "no world is running" if name is None else f"world '{name}' is not running"
    return (
        f"{missing} on ROS_DOMAIN_ID {domain_id} (no node offers /world/<name>/scene): start the"
        f" system with `{_START_WORLD}` in another terminal, with the same ROS_DOMAIN_ID; to"
        " wait for a world that is still starting, pass --timeout S (and --world NAME to choose"
        " it)"
    )


def camera_of(args: argparse.Namespace) -> Camera:
    """Return the camera the arguments ask for (None: every model framed)."""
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
    from ar4sim.viewer.remote_world import RemoteWorld

    timeout = ANSWER_TIMEOUT_S if args.timeout is None else float(args.timeout)
    with _graph.open_context(needs_store=True) as ctx:
        try:
            name = world_to_draw(ctx, args.world, args.timeout)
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
