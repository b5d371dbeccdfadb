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
    "python",
    "env",
    "topic",
    "service",
    "action",
    "node",
    "param",
    "lifecycle",
    "control",
    "moveit",
    "interface",
    "pkg",
    "snapshot",
    "image",
    "record_video",
    "plot",
    "demo",
    "bag",
    "dataset",
    "ar4_emulator",
    "router",
)

# Verbs whose standard output is not guarded: a launch routes its own output (its processes'
# lines) and shuts them down itself; a script run by `python` gets the one python gives it.
_OWN_STDOUT = ("launch", "python")


def installed_version() -> str:
    """Return the version of the installed `ar4sim` distribution, from its metadata."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("ar4sim")
    except PackageNotFoundError:
        # Run from a source tree that was never installed: there is no metadata to read.
        return "(version unknown: not installed)"


class _VersionAction(argparse.Action):
    """`--version`: print the installed version and exit.

    argparse's own "version" action wants the text when the parser is built; reading the
    distribution's metadata imports importlib.metadata, a good part of every command's start-up.
    """

    def __init__(self, option_strings: list[str], dest: str, help: str | None = None) -> None:
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, help=help)

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: object,
        option_string: str | None = None,
    ) -> None:
        """Print `ar4sim <version>` and end the command with 0."""
        print(f"ar4sim {installed_version()}")
        parser.exit()


def build_parser(verbs: tuple[str, ...] = VERBS) -> argparse.ArgumentParser:
    """Return the top-level parser with every verb registered (or those of `verbs`)."""
    parser = argparse.ArgumentParser(
        prog="ar4sim",
        description="The dual-arm Annin AR4 ROS 2 system in MuJoCo, with the ros2 verbs.",
    )
    parser.add_argument(
        "--version", action=_VersionAction, help="print the version of ar4sim and exit"
    )
    sub = parser.add_subparsers(dest="verb", metavar="VERB")
    for verb in verbs:
        importlib.import_module(f"ar4sim.cli.{verb}").register(sub)
    return parser


def _verb_module(word: str) -> str | None:
    """Return the module of the verb `word` names (`record-video`: record_video), else None."""
    module = word.replace("-", "_")
    return module if module in VERBS and module.replace("_", "-") == word else None


def main(argv: list[str] | None = None) -> int:
    """Run the command line; return the exit code."""
    argv = sys.argv[1:] if argv is None else argv
    # A command needs only its own verb's parser: the others' modules and their fifty-odd
    # sub-parsers are built for `--help` and for a mistyped verb, which list them all.
    verb = _verb_module(argv[0]) if argv else None
    parser = build_parser(VERBS if verb is None else (verb,))
    args = parser.parse_args(argv)
    func = getattr(args, "func", None)
    if func is None:
        parser.print_help()
        return 2
    try:
        # Every verb's output goes through the guard: a closed pipe ends the command quietly.
        with guarded_stdout() if args.verb not in _OWN_STDOUT else contextlib.nullcontext():
            code: int = func(args)
            sys.stdout.flush()
    except KeyboardInterrupt:
        return 130
    except (BrokenPipeError, StdoutClosedError):
        return stdout_closed()
    return code
