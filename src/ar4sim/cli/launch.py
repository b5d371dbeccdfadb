"""`ar4sim launch`: run a launch file, show its arguments (-s) or print its tree (-p).

`ar4sim launch PACKAGE FILE [name:=value …]` finds FILE in the package's share folder (or below
it); `ar4sim launch PATH [name:=value …]` takes a path. Arguments are checked before anything
starts: a value outside an argument's choices or a missing required argument stops the launch.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from ar4sim.cli._graph import CliError

if TYPE_CHECKING:
    from ar4sim.launch.actions.declare_launch_argument import DeclareLaunchArgument
    from ar4sim.launch.launch_description import LaunchDescription


class LaunchCommandError(CliError):
    """Bad input to `ar4sim launch`: the message says what and how to fix it."""


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add the `launch` verb."""
    parser = subparsers.add_parser(
        "launch",
        help="run a launch file (Python, XML or YAML)",
        description="Run a launch file: 'ar4sim launch PACKAGE FILE' or 'ar4sim launch PATH', "
        "with launch arguments as name:=value.",
    )
    parser.add_argument("package_or_path", help="a package name, or the path of a launch file")
    parser.add_argument(
        "rest",
        nargs="*",
        metavar="FILE_OR_ARG",
        help="the launch file in the package (when a package is given), then name:=value",
    )
    # As `ros2 launch`: -p and -s exclude each other, the rest combine.
    shown = parser.add_mutually_exclusive_group()
    shown.add_argument(
        "-s",
        "--show-args",
        "--show-arguments",
        action="store_true",
        help="show the launch file's arguments and exit",
    )
    shown.add_argument(
        "-p",
        "--print",
        "--print-description",
        dest="print_description",
        action="store_true",
        help="print the launch description and exit",
    )
    parser.add_argument(
        "-n",
        "--noninteractive",
        action="store_true",
        default=not sys.stdin.isatty(),
        help="run with no terminal associated (the default when stdin is not a terminal)",
    )
    parser.add_argument(
        "-a",
        "--show-all-subprocesses-output",
        action="store_true",
        help="show every process's output on screen, whatever its 'output' says "
        "(sets OVERRIDE_LAUNCH_PROCESS_OUTPUT=both)",
    )
    parser.add_argument(
        "--launch-prefix",
        help="a command put before every executable, e.g. --launch-prefix 'xterm -e gdb "
        "--args' (the launch argument launch-prefix)",
    )
    parser.add_argument(
        "--launch-prefix-filter",
        help="a regular expression: the prefix goes only before executables whose name "
        "matches it (needs --launch-prefix)",
    )
    parser.add_argument(
        "--processes",
        action="store_true",
        help="run every node as its own OS process instead of embedded",
    )
    parser.add_argument("-d", "--debug", action="store_true", help="show full tracebacks")
    parser.set_defaults(func=run_launch)


def resolve_launch_file(package_or_path: str, rest: list[str]) -> tuple[Path, list[str]]:
    """Return (launch file, launch arguments) from the command line's positional words."""
    from ar4sim.packages.index import PackageNotFoundError, get_package_share_directory

    candidate = Path(package_or_path)
    if candidate.is_file() or (":=" not in package_or_path and os.sep in package_or_path):
        if not candidate.is_file():
            raise LaunchCommandError(f"launch file not found: {candidate}")
        return candidate.resolve(), rest
    if not rest or ":=" in rest[0]:
        raise LaunchCommandError(
            f"'{package_or_path}' is not a file; give 'PACKAGE FILE' or the path of a launch file"
        )
    file_name, args = rest[0], rest[1:]
    try:
        share = get_package_share_directory(package_or_path)
    except PackageNotFoundError as exc:
        raise LaunchCommandError(str(exc)) from exc
    direct = share / file_name
    if direct.is_file():
        return direct, args
    found = sorted(p for p in share.rglob(os.path.basename(file_name)) if p.is_file())
    if len(found) == 1:
        return found[0], args
    if len(found) > 1:
        listed = ", ".join(str(p.relative_to(share)) for p in found)
        raise LaunchCommandError(
            f"'{file_name}' matches several files in package '{package_or_path}': {listed}"
        )
    launch_files = sorted(str(p.relative_to(share)) for p in share.rglob("*launch*") if p.is_file())
    raise LaunchCommandError(
        f"package '{package_or_path}' has no launch file '{file_name}' (in {share}); it has: "
        + (", ".join(launch_files) or "(none)")
    )


def parse_launch_arguments(words: list[str]) -> list[tuple[str, str]]:
    """Return the (name, value) pairs of `name:=value` words; raise for any other word."""
    pairs = []
    for word in words:
        name, sep, value = word.partition(":=")
        if not sep or not name:
            raise LaunchCommandError(
                f"'{word}' is not a launch argument; write launch arguments as name:=value"
            )
        pairs.append((name, value))
    return pairs


def prefix_arguments(args: argparse.Namespace) -> list[tuple[str, str]]:
    """Return `--launch-prefix` and its filter as the launch arguments that carry them.

    Like `ros2 launch`, they go last, so they win over a `launch-prefix:=` given as well.
    """
    if args.launch_prefix_filter is not None and args.launch_prefix is None:
        raise LaunchCommandError(
            "--launch-prefix-filter needs --launch-prefix: the filter says which executables "
            "the prefix goes before"
        )
    if args.launch_prefix_filter is not None:
        import re

        try:
            re.compile(args.launch_prefix_filter)
        except re.error as exc:
            raise LaunchCommandError(
                f"--launch-prefix-filter '{args.launch_prefix_filter}' is not a regular "
                f"expression: {exc}"
            ) from exc
    out = []
    if args.launch_prefix is not None:
        out.append(("launch-prefix", args.launch_prefix))
    if args.launch_prefix_filter is not None:
        out.append(("launch-prefix-filter", args.launch_prefix_filter))
    return out


def format_arguments(arguments: list[DeclareLaunchArgument]) -> str:
    """Return the arguments the way `ros2 launch -s` prints them."""
    if not arguments:
        return "\n  No arguments.\n"
    out = ["Arguments (pass arguments as '<name>:=<value>'):"]
    for argument in arguments:
        block = f"\n    '{argument.name}':"
        if argument.conditionally_included:
            block += " (conditionally included)"
        for line in argument.description.splitlines() or [""]:
            block += f"\n        {line}"
        if argument.default_value is not None:
            default = " + ".join(sub.describe() for sub in argument.default_value)
            block += f"\n        (default: {default})"
        out.append(block)
    return "\n".join(out) + "\n"


def check_arguments(description: LaunchDescription, given: list[tuple[str, str]]) -> list[str]:
    """Check the given values against the declared arguments; return warnings.

    A value outside an argument's choices, or a missing argument without default, raises.
    """
    from ar4sim.launch.errors import InvalidLaunchArgumentError

    declared = description.get_launch_arguments_with_include_launch_description_actions()
    values = dict(given)
    warnings = []
    names = {a.name for a, _ in declared}
    for name in values:
        if name not in names:
            warnings.append(
                f"argument '{name}' is not declared by the launch file (declared: "
                f"{', '.join(sorted(names)) or 'none'}); passing it on anyway"
            )
    for argument, includes in declared:
        if includes is not None:
            continue  # passed by an include, which checks them itself when it runs
        if argument.name in values:
            argument.check_value(values[argument.name])
        elif argument.default_value is None and not argument.conditionally_included:
            raise InvalidLaunchArgumentError(
                f"Required launch argument '{argument.name}' ({argument.description}) was not "
                f"given; pass {argument.name}:=VALUE"
            )
    return warnings


def run_launch(args: argparse.Namespace) -> int:
    """Run the `launch` verb; return the exit code."""
    from ar4sim.launch.compat_aliases import ros_launch_aliases
    from ar4sim.launch.errors import LaunchError
    from ar4sim.launch.launch_description_sources.python_launch_file_utilities import (
        LaunchFileRaisedError,
    )

    try:
        path, words = resolve_launch_file(args.package_or_path, list(args.rest))
        given = parse_launch_arguments(words)
        prefix = prefix_arguments(args)
        if args.show_all_subprocesses_output:
            os.environ["OVERRIDE_LAUNCH_PROCESS_OUTPUT"] = "both"
        with ros_launch_aliases():
            return _launch(path, given, prefix, args)
    except LaunchFileRaisedError as exc:
        from ar4sim.launch.utilities.user_traceback import format_user_traceback

        print(f"[ERROR] [launch]: {exc}", file=sys.stderr)
        print(format_user_traceback(exc), file=sys.stderr)
        return 1
    except (LaunchError, LaunchCommandError) as exc:
        print(f"[ERROR] [launch]: {exc}", file=sys.stderr)
        if args.debug:
            import traceback

            traceback.print_exc()
        return 1


def _launch(path: Path, given: list[tuple[str, str]], prefix: list[tuple[str, str]],
            args: argparse.Namespace) -> int:
    from ar4sim.launch.actions.include_launch_description import IncludeLaunchDescription
    from ar4sim.launch.execution.runtime import RunOptions
    from ar4sim.launch.introspection import format_launch_description
    from ar4sim.launch.launch_description import LaunchDescription
    from ar4sim.launch.launch_description_sources.any_launch_file_utilities import (
        get_launch_description_from_any_launch_file,
    )
    from ar4sim.launch.launch_description_sources.launch_description_source import (
        LaunchDescriptionSource,
    )
    from ar4sim.launch.launch_service import LaunchService

    description = get_launch_description_from_any_launch_file(str(path))
    if args.show_args:
        print(format_arguments(description.get_launch_arguments()), end="")
        return 0
    if args.print_description:
        print(format_launch_description(description))
        return 0
    for warning in check_arguments(description, given):
        print(f"[WARNING] [launch]: {warning}", file=sys.stderr)
    given = given + prefix  # not the file's own arguments: no warning that it lacks them
    service = LaunchService(
        argv=[str(path), *(f"{k}:={v}" for k, v in given)],
        debug=args.debug,
        noninteractive=args.noninteractive,
        options=RunOptions(processes=args.processes),
    )
    service.include_launch_description(
        LaunchDescription(
            [
                IncludeLaunchDescription(
                    LaunchDescriptionSource(description, str(path)), launch_arguments=given
                )
            ]
        )
    )
    return service.run()
