"""Entry point of the `ar4sim` command: one sub-command per ros2 verb.

Each verb lives in its own module `ar4sim.cli.<verb>` with `register(subparsers)`, which adds its
parser and sets `func(args) -> int` as the default. Verb modules import heavy libraries inside
their functions, so that `ar4sim --help` and `ar4sim launch` start fast.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import sys

from ar4sim.cli._graph import StdoutClosedError, guarded_stdout, stdout_closed

# Verb modules, in the order `--help` lists them. Add a verb by adding its module here.
VERBS: tuple[str, ...] = (
    "launch",
    "run",
    "topic",
    "service",
    "action",
    "node",
    "param",
    "control",
    "interface",
    "pkg",
    "snapshot",
    "record_video",
    "demo",
)


def installed_version() -> str:
    """Return the version of the installed `ar4sim` distribution, from its metadata."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("ar4sim")
    except PackageNotFoundError:
        # Run from a source tree that was never installed: there is no metadata to read.
        return "(version unknown: not installed)"


def build_parser() -> argparse.ArgumentParser:
    """Return the top-level parser with every verb registered."""
    parser = argparse.ArgumentParser(
        prog="ar4sim",
        description="The dual-arm Annin AR4 ROS 2 system in MuJoCo, with the ros2 verbs.",
    )
    parser.add_argument(
        "--version", action="version", version=f"ar4sim {installed_version()}",
        help="print the version of ar4sim and exit",
    )
    sub = parser.add_subparsers(dest="verb", metavar="VERB")
    for verb in VERBS:
        importlib.import_module(f"ar4sim.cli.{verb}").register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line; return the exit code."""
    parser = build_parser()
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    func = getattr(args, "func", None)
    if func is None:
        parser.print_help()
        return 2
    try:
        # Every verb's output goes through the guard: a closed pipe ends the command quietly.
        # A launch routes its own output (its processes' lines) and shuts them down itself.
        with guarded_stdout() if args.verb != "launch" else contextlib.nullcontext():
            code: int = func(args)
            sys.stdout.flush()
    except KeyboardInterrupt:
        return 130
    except (BrokenPipeError, StdoutClosedError):
        return stdout_closed()
    return code
