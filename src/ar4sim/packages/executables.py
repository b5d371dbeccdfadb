"""Executables installed in packages' `lib/<package>/` folders, as `ros2 run` finds them.

ament_python installs a package's console scripts and scripts as `<prefix>/lib/<package>/<exe>`.
`ar4sim run` and a launch file's `Node(package=…, executable=…)` turn to them when ar4sim's own
registry has no such executable. A Python program among them runs with ar4sim's rclpy layer
(`python -m ar4sim python FILE ARGS`); anything else is executed as it is.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping
from pathlib import Path

from ar4sim.packages.index import PackageNotFoundError, get_package_prefix

# How far into a file its `#!` line is looked for.
_SHEBANG_BYTES = 256


def _lib_dir(package: str, environ: Mapping[str, str] | None) -> Path | None:
    """Return `<prefix>/lib/<package>` of the package's prefix, None where there is no package."""
    try:
        return get_package_prefix(package, environ) / "lib" / package
    except PackageNotFoundError:
        return None


def _is_executable(path: Path) -> bool:
    return path.is_file() and os.access(path, os.X_OK)


def find_installed(
    package: str, executable: str, environ: Mapping[str, str] | None = None
) -> Path | None:
    """Return `<prefix>/lib/<package>/<executable>` where it is an executable file, else None."""
    lib = _lib_dir(package, environ)
    if lib is None or os.sep in executable or executable in ("", os.curdir, os.pardir):
        return None
    candidate = lib / executable
    return candidate if _is_executable(candidate) else None


def installed_executables(package: str, environ: Mapping[str, str] | None = None) -> list[str]:
    """Return the names of the executable files in the package's `lib/<package>/`, sorted."""
    lib = _lib_dir(package, environ)
    if lib is None or not lib.is_dir():
        return []
    return sorted(path.name for path in lib.iterdir() if _is_executable(path))


def is_python_program(path: Path) -> bool:
    """Tell whether `path` is a Python program: a `.py` file, or a `#!` line naming python."""
    if path.suffix == ".py":
        return True
    try:
        with path.open("rb") as handle:
            head = handle.read(_SHEBANG_BYTES)
    except OSError:
        return False
    if not head.startswith(b"#!"):
        return False
    line = head[2:].split(b"\n", 1)[0].decode("utf-8", "replace").split()
    # `#!/usr/bin/python3`, `#!/usr/bin/env python3`, `#!/usr/bin/env -S python3 -u`
    words = [os.path.basename(word) for word in line if not word.startswith("-")]
    return any(word.startswith("python") for word in words)


def command_line(path: Path, argv: list[str]) -> list[str]:
    """Return the command that runs installed executable `path` with `argv`.

    A Python program runs under this interpreter with the rclpy layer active, whatever its `#!`
    line names: that interpreter may lack ar4sim, and the layer is what makes its `import
    rclpy` work without ROS 2.
    """
    if is_python_program(path):
        return [sys.executable, "-m", "ar4sim", "python", str(path), *argv]
    return [str(path), *argv]


def unknown_executable_message(
    package: str,
    executable: str,
    registered: list[str],
    known_packages: list[str],
    environ: Mapping[str, str] | None = None,
) -> str:
    """Say that `package` has no `executable`, listing what it offers (registry and lib folder).

    `registered` holds the package's executables in ar4sim's registry, `known_packages` the
    packages that registry knows (listed where `package` is found nowhere).
    """
    offered = sorted(set(registered) | set(installed_executables(package, environ)))
    if offered:
        return f"package '{package}' has no executable '{executable}'; it offers: " + ", ".join(
            offered
        )
    lib = _lib_dir(package, environ)
    if lib is not None:
        return f"package '{package}' has no executables ({lib} holds none)"
    return (
        f"no package '{package}' with executables (none on AMENT_PREFIX_PATH either); known "
        "packages: " + ", ".join(known_packages)
    )
