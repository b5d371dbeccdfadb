"""Entry point of the `ar4sim` command: one sub-command per ros2 verb.

Each verb lives in its own module `ar4sim.cli.<verb>` with `register(subparsers)`, which adds its
parser and sets `func(args) -> int` as the default. Verb modules import heavy libraries inside
their functions, so that `ar4sim --help` and `ar4sim launch` start fast.
"""

from __future__ import annotations

import argparse
import importlib
import sys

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


def build_parser() -> argparse.ArgumentParser:
    """Return the top-level parser with every verb registered."""
    parser = argparse.ArgumentParser(
        prog="ar4sim",
        description="The dual-arm Annin AR4 ROS 2 system in MuJoCo, with the ros2 verbs.",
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
        code: int = func(args)
    except KeyboardInterrupt:
        return 130
    return code
