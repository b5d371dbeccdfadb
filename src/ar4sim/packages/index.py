"""The ament resource index, read the way ament_index_python reads it.

A prefix holds `share/ament_index/resource_index/packages/<name>` (an empty marker file) and
`share/<name>/` for each package. The project's own packages live in such a prefix inside the
installed `ar4sim` package; `AMENT_PREFIX_PATH` adds the user's prefixes in front of it, so a
user's package (or a real ROS 2 install) of the same name wins, as later overlays do in ROS 2.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

_MARKERS = Path("share", "ament_index", "resource_index", "packages")


class PackageNotFoundError(KeyError):
    """No prefix on the search path holds a package of that name."""

    def __init__(self, name: str, searched: list[Path]) -> None:
        self.name = name
        self.searched = searched
        where = ", ".join(str(p) for p in searched) or "(no prefixes)"
        super().__init__(
            f"package '{name}' not found; searched the prefixes {where} "
            "(add yours to AMENT_PREFIX_PATH)"
        )

    def __str__(self) -> str:
        return str(self.args[0])


def builtin_prefix() -> Path:
    """Return the prefix that holds the packages shipped with ar4sim."""
    return Path(__file__).resolve().parent.parent


def prefixes(environ: Mapping[str, str] | None = None) -> list[Path]:
    """Return the prefixes searched, in order: `AMENT_PREFIX_PATH` entries, then ar4sim's own."""
    env = os.environ if environ is None else environ
    found = [Path(p) for p in env.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    own = builtin_prefix()
    if own not in found:
        found.append(own)
    return found


def get_packages_with_prefixes(environ: Mapping[str, str] | None = None) -> dict[str, Path]:
    """Map every package name found to the first prefix that holds it."""
    result: dict[str, Path] = {}
    for prefix in prefixes(environ):
        marker_dir = prefix / _MARKERS
        if not marker_dir.is_dir():
            continue
        for marker in sorted(marker_dir.iterdir()):
            if marker.is_file() and not marker.name.startswith("."):
                result.setdefault(marker.name, prefix)
    return result


def get_package_prefix(name: str, environ: Mapping[str, str] | None = None) -> Path:
    """Return the prefix of package `name`, or raise PackageNotFoundError."""
    searched = prefixes(environ)
    for prefix in searched:
        if (prefix / _MARKERS / name).is_file():
            return prefix
    raise PackageNotFoundError(name, searched)


def get_package_share_directory(name: str, environ: Mapping[str, str] | None = None) -> Path:
    """Return `<prefix>/share/<name>` for package `name`, or raise PackageNotFoundError."""
    return get_package_prefix(name, environ) / "share" / name
