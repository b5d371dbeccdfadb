"""Package look-ups with the signatures and return types of ROS 2's `ament_index_python.packages`.

ROS 2 returns strings where ar4sim's index returns paths; this module converts and nothing else.
"""

from __future__ import annotations

from pathlib import Path

from ar4sim.packages import index
from ar4sim.packages.index import PackageNotFoundError

__all__ = [
    "PackageNotFoundError",
    "get_package_prefix",
    "get_package_share_directory",
    "get_package_share_path",
    "get_packages_with_prefixes",
    "get_search_paths",
]


def get_search_paths() -> list[str]:
    """Return the prefixes searched for packages, in order."""
    return [str(p) for p in index.prefixes()]


def get_packages_with_prefixes() -> dict[str, str]:
    """Map every package name found to the prefix that holds it."""
    return {name: str(prefix) for name, prefix in index.get_packages_with_prefixes().items()}


def get_package_prefix(package_name: str) -> str:
    """Return the prefix of `package_name`; raise PackageNotFoundError if no prefix holds it."""
    return str(index.get_package_prefix(package_name))


def get_package_share_directory(package_name: str, print_warning: bool = True) -> str:
    """Return the share folder of `package_name`; raise PackageNotFoundError if unknown.

    `print_warning` is accepted for compatibility; the share folder of an indexed package exists.
    """
    return str(index.get_package_share_directory(package_name))


def get_package_share_path(package_name: str, print_warning: bool = True) -> Path:
    """Return the share folder of `package_name` as a Path."""
    return index.get_package_share_directory(package_name)
