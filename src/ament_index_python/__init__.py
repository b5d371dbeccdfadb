"""The `ament_index_python` API, answered by ar4sim's package index.

Code written for ROS 2 (xacro's `$(find pkg)`, launch files) imports this module; every call here
goes to `ar4sim.packages.index`, so there is one index, not two.
"""

from ament_index_python.packages import (
    PackageNotFoundError,
    get_package_prefix,
    get_package_share_directory,
    get_package_share_path,
    get_packages_with_prefixes,
    get_search_paths,
)

__all__ = [
    "PackageNotFoundError",
    "get_package_prefix",
    "get_package_share_directory",
    "get_package_share_path",
    "get_packages_with_prefixes",
    "get_search_paths",
]
