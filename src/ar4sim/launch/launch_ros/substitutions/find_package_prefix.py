"""`FindPackagePrefix`, under the module name ar4sim used before `find_package`."""

from ar4sim.launch.launch_ros.substitutions.find_package import FindPackagePrefix

__all__ = ["FindPackagePrefix"]
