"""`rviz2`: serve the web viewer of the graph and print its address.

Arguments (before `--ros-args`): `--host ADDRESS` (default 127.0.0.1; `0.0.0.0` opens the page
to other machines, and then the page asks for a token: the address printed at start carries it,
and `AR4SIM_VIEWER_TOKEN` sets it instead of a fresh one each start), `--port N` (default 8080,
or the next free one), `--rate HZ` (updates per second, default 60), `--demo-motion` (a short
scripted wave of every arm once its trajectory controller is active, so that a new user sees them
move). RViz's `-d/--display-config FILE` and its other display flags are accepted and not read:
the page shows every robot of the graph.
"""

from __future__ import annotations

import argparse
import logging
import os
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ar4sim.nodes.registry import RunContext

_LOG = logging.getLogger("rviz2")
HOST_ENV = "AR4SIM_VIEWER_HOST"
PORT_ENV = "AR4SIM_VIEWER_PORT"


class Rviz2ArgsError(Exception):
    """Arguments the viewer does not take."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        raise Rviz2ArgsError(f"rviz2: {message}; usage: {self.format_usage().strip()}")


def parse_args(argv: list[str]) -> argparse.Namespace:
    """Return the viewer's options in `argv` (the part before `--ros-args`)."""
    own = argv[: argv.index("--ros-args")] if "--ros-args" in argv else list(argv)
    parser = _Parser(prog="rviz2", add_help=False)
    parser.add_argument("-d", "--display-config", default="")
    parser.add_argument("--host", default=os.environ.get(HOST_ENV, "127.0.0.1"))
    parser.add_argument("--port", type=int, default=int(os.environ.get(PORT_ENV, "8080")))
    parser.add_argument("--rate", type=float, default=60.0)
    parser.add_argument("--demo-motion", action="store_true")
    # RViz's own display flags (-f FRAME, --fullscreen, -s SPLASH …) mean nothing to a web
    # page: kept aside, so that launch files written for RViz run unmodified.
    args, ignored = parser.parse_known_args(own)
    args.ignored = ignored
    return args


def main(run: RunContext) -> int:
    """Serve the page until shutdown; return the exit code."""
    from ar4sim.viewer.app import Viewer, ViewerOptions
    from ar4sim.viewer.errors import ViewerError

    try:
        args = parse_args(run.argv)
        viewer = Viewer(run.graph, ViewerOptions(host=args.host, port=args.port,
                                                 rate_hz=args.rate,
                                                 demo_motion=args.demo_motion),
                        cli_args=run.argv)
    except (Rviz2ArgsError, ViewerError, ValueError) as exc:
        _LOG.error(str(exc))
        return 2
    if args.display_config:
        viewer.logger.info(f"display config '{args.display_config}' is not read: the page shows "
                           "every robot of the graph")
    if args.ignored:
        viewer.logger.info("RViz options without meaning for the web page, ignored: "
                           + " ".join(args.ignored))
    print(f"rviz2: the viewer is at {viewer.url}", flush=True)
    if viewer.gate is not None and args.host in ("0.0.0.0", "", "::"):
        # The address above is this machine's own; elsewhere only the host part differs.
        print("rviz2: from other machines, put this machine's address in place of 127.0.0.1 "
              "(the token is the same)", flush=True)
    ready = getattr(run, "ready", None)
    if ready is not None:
        ready.set()
    try:
        run.shutdown.wait()
    finally:
        viewer.close()
    return 0
