"""`ar4sim python SCRIPT [ARGS…]` / `ar4sim python -m MODULE [ARGS…]`: run Python with the layer.

The script runs as `python SCRIPT ARGS` runs it (its `sys.argv`, as `__main__`, its folder first
on `sys.path`, its exit status, an uncaught exception printed through `sys.excepthook`, Ctrl-C
as KeyboardInterrupt), with `import rclpy`, `tf2_ros` and the interface packages answered by
ar4sim (`ar4sim.rclpy.aliases`, and its shadowing rule: `--force` uses ar4sim's layer even where
a ROS 2 rclpy is installed).
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable
from types import TracebackType

# What `python` returns for a script it cannot open, and for an uncaught exception.
_EXIT_CANNOT_OPEN = 2
_EXIT_ERROR = 1
_EXIT_INTERRUPTED = 130


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add the `python` verb."""
    parser = subparsers.add_parser(
        "python",
        help="run a Python script or module with ar4sim's rclpy layer",
        description=(
            "Run 'SCRIPT [ARGS...]' or '-m MODULE [ARGS...]' as python runs it, with 'import "
            "rclpy', 'tf2_ros' and the message packages answered by ar4sim."
        ),
    )
    parser.add_argument(
        "--force",
        action="store_true",
        help="use ar4sim's rclpy layer even where a ROS 2 rclpy is installed "
        "(as AR4SIM_RCLPY=ar4sim does)",
    )
    parser.add_argument("-m", dest="module", metavar="MODULE", help="run library module MODULE")
    parser.add_argument("argv", nargs=argparse.REMAINDER, help="SCRIPT and its arguments")
    parser.set_defaults(func=run_python)


def run_python(args: argparse.Namespace) -> int:
    """Run the `python` verb; return the script's exit status."""
    from ar4sim.rclpy.aliases import install_aliases

    words = list(args.argv)
    if args.module is None and not words:
        print("ar4sim python: give a SCRIPT or -m MODULE to run", file=sys.stderr)
        return _EXIT_CANNOT_OPEN
    try:
        install_aliases(force=True if args.force else None)
    except ValueError as exc:  # a bad AR4SIM_RCLPY
        print(f"ar4sim python: {exc}", file=sys.stderr)
        return _EXIT_CANNOT_OPEN
    if args.module is not None:
        return _run_module(args.module, words)
    return _run_script(words[0], words[1:])


def _run_script(script: str, argv: list[str]) -> int:
    """Run file `script` as `__main__` with `argv` after it; return its exit status."""
    import runpy

    if not os.path.isfile(script):
        reason = "No such file or directory" if not os.path.exists(script) else "Is a directory"
        print(
            f"{sys.executable}: can't open file {os.path.abspath(script)!r}: {reason}",
            file=sys.stderr,
        )
        return _EXIT_CANNOT_OPEN
    sys.argv = [script, *argv]
    # Python puts the script's folder (links resolved) first, where the command's own was.
    sys.path[0] = os.path.dirname(os.path.realpath(script))
    return _guarded(lambda: runpy.run_path(script, run_name="__main__"), script)


def _run_module(module: str, argv: list[str]) -> int:
    """Run library module `module` as `__main__` (as `python -m`); return its exit status."""
    import importlib.util
    import runpy

    sys.path[0] = os.getcwd()
    try:
        spec = importlib.util.find_spec(module)
    except (ImportError, ValueError):
        spec = None
    if spec is None or spec.origin is None:
        print(f"{sys.executable}: No module named {module}", file=sys.stderr)
        return _EXIT_ERROR
    sys.argv = [spec.origin, *argv]
    return _guarded(
        lambda: runpy.run_module(module, run_name="__main__", alter_sys=True), spec.origin
    )


def _guarded(run: Callable[[], object], origin: str) -> int:
    """Call `run`, turning SystemExit and uncaught exceptions into what python makes of them."""
    try:
        run()
    except SystemExit as exc:
        return _exit_status(exc.code)
    except BaseException as exc:  # noqa: BLE001 - every uncaught exception ends a script
        _report(exc, origin)
        return _EXIT_INTERRUPTED if isinstance(exc, KeyboardInterrupt) else _EXIT_ERROR
    return 0


def _exit_status(code: object) -> int:
    """Return the status `sys.exit(code)` gives: None is 0, an int itself, else printed and 1."""
    if code is None:
        return 0
    if isinstance(code, int):
        return code
    print(code, file=sys.stderr)
    return _EXIT_ERROR


def _report(exc: BaseException, origin: str) -> None:
    """Print `exc` through sys.excepthook, from the script's first frame on (as python does)."""
    tb: TracebackType | None = exc.__traceback__
    # The frames of this runner and of runpy come before the script's; python shows none.
    real = os.path.realpath(origin)
    while tb is not None and os.path.realpath(tb.tb_frame.f_code.co_filename) != real:
        tb = tb.tb_next
    if tb is not None:
        # The hook prints the exception's own traceback, whatever it is handed.
        exc = exc.with_traceback(tb)
    sys.stdout.flush()
    sys.excepthook(type(exc), exc, exc.__traceback__)
