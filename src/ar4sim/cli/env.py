"""`ar4sim env`: the shell lines after which plain `python my_node.py` uses ar4sim's rclpy layer.

`eval "$(ar4sim env)"` puts the bin folder of ar4sim's Python first on PATH (so `python` is the
one ar4sim is installed in) and the boot folder on PYTHONPATH, whose `sitecustomize.py` makes
`import rclpy` resolve to ar4sim in every interpreter of that shell. Where a ROS 2 rclpy is
importable, it prints no line that would shadow it (only comments that say so), unless forced.
"""

from __future__ import annotations

import argparse
import os
import shlex
import sys
from pathlib import Path

#: The folder whose sitecustomize.py installs the aliases at interpreter start.
BOOT_DIR = Path(__file__).resolve().parent.parent / "rclpy" / "boot"
SHELLS = ("sh", "fish")


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add the `env` verb."""
    parser = subparsers.add_parser(
        "env",
        help="print shell lines that make plain 'python' use ar4sim's rclpy layer",
        description="Print the lines for 'eval \"$(ar4sim env)\"' (bash, zsh, sh) or "
        "'ar4sim env --shell fish | source': python and 'import rclpy' are then ar4sim's.",
    )
    parser.add_argument(
        "--shell", choices=SHELLS, default="sh", help="the shell's syntax (default: sh)"
    )
    parser.add_argument(
        "--force",
        action="store_true",
        help="use ar4sim's layer even where a ROS 2 rclpy is installed (sets AR4SIM_RCLPY=ar4sim "
        "in the shell)",
    )
    parser.set_defaults(func=print_env)


def print_env(args: argparse.Namespace) -> int:
    """Run the `env` verb: print the lines; say on stderr what they do."""
    from ar4sim.rclpy.aliases import forced_by_environment, real_rclpy_origin

    try:
        forced = args.force or forced_by_environment()
    except ValueError as exc:
        print(f"ar4sim env: {exc}", file=sys.stderr)
        return 2
    origin = real_rclpy_origin()
    lines = env_lines(
        shell=args.shell,
        bin_dir=Path(sys.executable).parent,
        boot_dir=BOOT_DIR,
        shadowed_by=None if forced else origin,
        force=args.force,
    )
    print("\n".join(lines))
    if origin is not None and not forced:
        print(
            f"ar4sim env: a ROS 2 rclpy is installed ({origin}); nothing printed would shadow it. "
            "'ar4sim env --force' uses ar4sim's layer anyway.",
            file=sys.stderr,
        )
    return 0


def env_lines(
    *, shell: str, bin_dir: Path, boot_dir: Path, shadowed_by: str | None, force: bool
) -> list[str]:
    """Return the lines to evaluate, comments first; none but comments where shadowed."""
    from ar4sim.rclpy.aliases import FORCE_ENV, FORCE_VALUE

    if shadowed_by is not None:
        return [
            f"# ar4sim env: a ROS 2 rclpy is installed ({shadowed_by}); leaving python and",
            "# 'import rclpy' as they are. Run 'ar4sim env --force' to use ar4sim's layer anyway.",
        ]
    lines = [
        f"# ar4sim env: 'python' is {bin_dir / 'python'} and 'import rclpy' is ar4sim's layer",
        f"# (boot folder {boot_dir} on PYTHONPATH).",
    ]
    bin_q, boot_q = shlex.quote(str(bin_dir)), shlex.quote(str(boot_dir))
    if shell == "fish":
        lines += [f"set -gx PATH {bin_q} $PATH", f"set -gx PYTHONPATH {boot_q} $PYTHONPATH"]
        if force:
            lines.append(f"set -gx {FORCE_ENV} {FORCE_VALUE}")
        return lines
    lines += [
        f'export PATH={bin_q}"${{PATH:+{os.pathsep}$PATH}}"',
        f'export PYTHONPATH={boot_q}"${{PYTHONPATH:+{os.pathsep}$PYTHONPATH}}"',
    ]
    if force:
        lines.append(f"export {FORCE_ENV}={FORCE_VALUE}")
    return lines
