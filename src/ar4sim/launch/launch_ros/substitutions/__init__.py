"""The substitutions of launch_ros."""

from ar4sim.launch.launch_ros.substitutions.find_package_prefix import FindPackagePrefix
from ar4sim.launch.launch_ros.substitutions.find_package_share import FindPackageShare

__all__ = ["FindPackagePrefix", "FindPackageShare"]
