"""Find ament-style packages by name: the project's own share folders and the user's prefixes."""

from ar4sim.packages.index import (
    PackageNotFoundError,
    builtin_prefix,
    get_package_prefix,
    get_package_share_directory,
    get_packages_with_prefixes,
    prefixes,
)

__all__ = [
    "PackageNotFoundError",
    "builtin_prefix",
    "get_package_prefix",
    "get_package_share_directory",
    "get_packages_with_prefixes",
    "prefixes",
]
