"""The `gz_server` executable: `gz sim`'s server, taking its arguments (`-r -v 4 WORLD`).

Flags: `-r` run at once (otherwise the world starts paused, as Gazebo does), `-v N` /
`--verbose N` verbosity 0-4, `-s` server only (always true here), `--iterations N` stop after N
steps, `-z HZ` ignored update-rate hint. The one positional argument is the world file; without
one the world is an empty one (ground plane, sun, gravity). Arguments after `--ros-args` are the
node's.
"""

from __future__ import annotations

import argparse
import logging
import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ar4sim.control.hardware.plugins import HardwareFactory
    from ar4sim.nodes.registry import RunContext
    from ar4sim.sim.ros2_control_plugin import PluginConfig

_LOG = logging.getLogger("ar4sim.gz_server")
# What concerns the graph rather than Gazebo (another world on the domain) is said whatever -v is.
_GRAPH_LOG = logging.getLogger("ar4sim.gz_server.graph")
_GRAPH_LOG.setLevel(logging.WARNING)
# Gazebo's own empty world, for a server started without a world file.
EMPTY_WORLD = """<?xml version="1.0"?>
<sdf version="1.6"><world name="empty">
  <physics name="1ms" type="ignored"><max_step_size>0.001</max_step_size>
    <real_time_factor>1.0</real_time_factor></physics>
  <include><uri>model://sun</uri></include>
  <include><uri>model://ground_plane</uri></include>
</world></sdf>
"""
_VERBOSITY = {0: logging.CRITICAL, 1: logging.ERROR, 2: logging.WARNING, 3: logging.INFO,
              4: logging.DEBUG}


class GzArgsError(Exception):
    """Arguments the world server does not take."""


@dataclass(frozen=True)
class ServerOptions:
    """What the arguments ask for."""

    world_file: str
    run: bool
    verbosity: int
    iterations: int
    server_only: bool = False
    physics_engine: str = ""
    """The gz-physics plugin asked for (`--physics-engine`); the world steps with MuJoCo."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        raise GzArgsError(f"gz_server: {message}; usage: {self.format_usage().strip()}")


def parse_gz_args(argv: list[str]) -> ServerOptions:
    """Return the options in `argv` (the part before `--ros-args`); raise GzArgsError if bad."""
    own = argv[: argv.index("--ros-args")] if "--ros-args" in argv else list(argv)
    parser = _Parser(prog="gz_server", add_help=False)
    parser.add_argument("-r", action="store_true", help="run at once")
    parser.add_argument("-v", "--verbose", type=int, default=1, choices=range(5))
    parser.add_argument("-s", action="store_true", help="server only (always)")
    parser.add_argument("-g", action="store_true", help="GUI only (not available)")
    parser.add_argument("--iterations", type=int, default=0)
    parser.add_argument("-z", type=float, default=0.0)
    parser.add_argument("--headless-rendering", action="store_true")
    parser.add_argument("--physics-engine", default="")
    parser.add_argument("world", nargs="?", default="")
    args = parser.parse_args(own)
    if args.g:
        raise GzArgsError("gz_server: -g (GUI only) is not available; the world server runs "
                          "without a GUI (use the viewer for pictures)")
    if args.iterations < 0:
        raise GzArgsError("gz_server: --iterations must be >= 0")
    return ServerOptions(args.world, args.r, args.verbose, args.iterations, args.s,
                         args.physics_engine)


def resolve_world(name: str, environ: dict[str, str] | None = None) -> Path | None:
    """Return the world file `name` names: a path, or a file on GZ_SIM_RESOURCE_PATH."""
    from ar4sim.sim.sdf import resource_paths

    if not name:
        return None
    path = Path(name).expanduser()
    if path.is_file():
        return path
    if not path.is_absolute():
        for folder in resource_paths(os.environ if environ is None else environ):
            if (folder / name).is_file():
                return folder / name
    if name in ("empty.sdf", "empty.world"):
        return None
    raise GzArgsError(
        f"gz_server: world file '{name}' not found (looked in the current folder and on "
        "GZ_SIM_RESOURCE_PATH)"
    )


def main(run: RunContext) -> int:
    """Run the world server until shutdown (or --iterations); return the exit code."""
    from ar4sim.graph import MultiThreadedExecutor
    from ar4sim.sim.errors import SimError
    from ar4sim.sim.pacing import real_time_factor_from_env
    from ar4sim.sim.sdf import load_world, parse_world
    from ar4sim.sim.world import World
    from ar4sim.sim.world_server import WorldServer

    try:
        options = parse_gz_args(run.argv)
        path = resolve_world(options.world_file)
        sdf = load_world(path) if path is not None else parse_world(EMPTY_WORLD, "<empty world>")
        world = World(sdf, real_time_factor_override=real_time_factor_from_env())
    except (GzArgsError, SimError) as exc:
        _LOG.error(str(exc))
        return 2 if isinstance(exc, GzArgsError) else 1
    _LOG.setLevel(_VERBOSITY[options.verbosity])
    if options.physics_engine:
        _LOG.info("physics engine '%s' asked for; this world steps with MuJoCo",
                  options.physics_engine)
    warning = second_world_warning(run.graph, world.name)
    if warning:
        _GRAPH_LOG.warning(warning)

    def make_manager(urdf: str, config: PluginConfig, parameters: dict[str, object],
                     hardware: dict[str, HardwareFactory]) -> Any:
        return _manager_node(run, urdf, config, parameters, hardware)

    try:
        server = WorldServer(run.graph, world, cli_args=run.argv, make_manager=make_manager)
    except SimError as exc:
        _LOG.error(str(exc))
        return 1
    executor = MultiThreadedExecutor()
    executor.add_node(server.node)
    server.start(paused=not options.run)
    from ar4sim.viewer.gazebo_window import open_gazebo_window

    # `gz sim` without -s opens its window: MuJoCo's viewer, where there is a display.
    window = open_gazebo_window(world, options.server_only)
    _LOG.info("world '%s' %s (step %.4f s, real-time factor %s)", world.name,
              "running" if options.run else "paused", world.step_size_s, world.real_time_factor)
    try:
        while not run.shutdown.is_set():
            executor.spin_once(timeout_s=0.1)
            if options.iterations and world.time_ns >= options.iterations * world.step_ns:
                break
    finally:
        if window is not None:
            window.close()
        server.close()
        for robot in server.robots:
            robot.owner.shutdown()
        executor.shutdown()
    return 0


def second_world_warning(graph: Any, name: str) -> str | None:
    """Return what to tell a user who starts a world where one already runs, else None.

    Two worlds on one domain both publish /clock, and the second system's nodes (`/left/…`)
    answer beside the first's, so what a terminal sees is a mix of both.
    """
    from ar4sim.viewer.remote_world import world_names

    running = world_names(graph)
    if not running:
        return None
    domain = graph.domain_id
    same = " (this one's name too: its services would be answered twice)" if name in running else ""
    return (
        f"a world is already running on ROS_DOMAIN_ID={domain}: {', '.join(running)}{same}. "
        "Both would publish /clock and a second system's nodes would answer beside the first's. "
        f"Stop the first, or start this one on a domain of its own, e.g. "
        f"`ROS_DOMAIN_ID={domain + 1 if domain < 232 else 1} ar4sim launch …`"
    )


def _manager_node(
    run: RunContext, urdf: str, config: PluginConfig, parameters: dict[str, object],
    hardware: dict[str, HardwareFactory],
) -> Any:
    """Return a robot's controller manager node, serving from threads of its own."""
    from ar4sim.nodes.controller_manager.manager_node import ControllerManagerNode

    node = ControllerManagerNode(
        run.graph, urdf, namespace=config.namespace,
        parameters={**parameters, "use_sim_time": True}, hardware=hardware,
    )
    node.spin_in_background()
    return node
