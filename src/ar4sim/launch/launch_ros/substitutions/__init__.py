"""The substitutions of launch_ros."""

from ar4sim.launch.launch_ros.substitutions.executable_in_package import ExecutableInPackage
from ar4sim.launch.launch_ros.substitutions.find_package import (
    FindPackage,
    FindPackagePrefix,
    FindPackageShare,
)
from ar4sim.launch.launch_ros.substitutions.parameter import Parameter

__all__ = [
    "ExecutableInPackage",
    "FindPackage",
    "FindPackagePrefix",
    "FindPackageShare",
    "Parameter",
]
