"""`launch_ros.descriptions`: the parameter descriptions, under their newer module name."""

from ar4sim.launch.launch_ros.parameter_descriptions import ParameterFile, ParameterValue

__all__ = ["ParameterFile", "ParameterValue"]
