"""`ar4sim run PACKAGE EXECUTABLE [args] [--ros-args …]`: run one executable, like `ros2 run`.

A registered executable runs in this process with a graph Context of its own; SIGINT and
SIGTERM set its `RunContext.shutdown`, and its return value is the exit code. An executable
installed in a package's `lib/<package>/` folder replaces this process, as `ros2 run` runs it
(a Python one under `ar4sim python`, so that its `import rclpy` is ar4sim's layer).
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
from types import FrameType
from typing import TYPE_CHECKING

from ar4sim.cli._graph import CliError

if TYPE_CHECKING:
    from ar4sim.nodes.registry import Main


class RunCommandError(CliError):
    """Bad input to `ar4sim run`: the message says what and how to fix it."""


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add the `run` verb."""
    parser = subparsers.add_parser(
        "run",
        help="run one executable of a package",
        description="Run an executable: 'ar4sim run PACKAGE EXECUTABLE [args] [--ros-args ...]'.",
    )
    parser.add_argument(
        "--named-arg",
        action="append",
        default=[],
        metavar="NAME:=VALUE",
        help="a named argument, as an XML <node> <arg name= value=> child hands it over",
    )
    parser.add_argument("package")
    parser.add_argument("executable")
    parser.add_argument("argv", nargs=argparse.REMAINDER, help="arguments, then --ros-args ...")
    parser.set_defaults(func=run_executable)


def parse_named_args(words: list[str]) -> dict[str, str]:
    """Return the NAME:=VALUE words as a dict; raise RunCommandError for any other form."""
    named: dict[str, str] = {}
    for word in words:
        name, sep, value = word.partition(":=")
        if not sep or not name:
            raise RunCommandError(f"--named-arg '{word}' is not NAME:=VALUE")
        named[name] = value
    return named


def run_executable(args: argparse.Namespace) -> int:
    """Run the `run` verb; return the executable's exit code."""
    from ar4sim.nodes.catalog import default_registry
    from ar4sim.packages.executables import (
        command_line,
        find_installed,
        unknown_executable_message,
    )

    registry = default_registry()
    try:
        named = parse_named_args(args.named_arg)
        if (args.package, args.executable) not in registry:
            installed = find_installed(args.package, args.executable)
            if installed is None:
                raise RunCommandError(
                    unknown_executable_message(
                        args.package,
                        args.executable,
                        registry.executables(args.package),
                        registry.packages(),
                    )
                )
            command = command_line(installed, list(args.argv))
            sys.stdout.flush()
            os.execv(command[0], command)
        entry = registry.get(args.package, args.executable)
        unknown = sorted(set(named) - set(entry.named_args))
        if unknown:
            raise RunCommandError(
                f"{args.package}/{args.executable} does not take named argument(s) "
                f"{', '.join(unknown)}; it accepts: {', '.join(entry.named_args) or '(none)'}"
            )
    except RunCommandError as exc:
        print(f"ar4sim run: {exc}", file=sys.stderr)
        return 1
    return _run_registered(entry.load(), list(args.argv), named)


def _run_registered(main: Main, argv: list[str], named: dict[str, str]) -> int:
    from ar4sim.graph import GraphError
    from ar4sim.launch.execution.graph_seam import open_graph_context
    from ar4sim.launch.execution.node_logging import ros_console_logging
    from ar4sim.nodes.registry import RunContext

    graph = open_graph_context()
    run = RunContext(argv=argv, graph=graph, named_args=named)

    def stop(signum: int, _frame: FrameType | None) -> None:
        run.shutdown.set()

    previous = {s: signal.signal(s, stop) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        with ros_console_logging():
            return int(main(run) or 0)
    except GraphError as exc:  # its --ros-args, a parameter file, a name: said in one line
        print(f"ar4sim run: {exc}", file=sys.stderr)
        return 1
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
        graph.close()

