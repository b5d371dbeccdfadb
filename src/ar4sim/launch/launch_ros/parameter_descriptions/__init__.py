"""Parameter descriptions of launch_ros: ParameterFile and ParameterValue."""

from ar4sim.launch.launch_ros.parameter_descriptions.parameter_file import ParameterFile
from ar4sim.launch.launch_ros.parameter_descriptions.parameter_value import ParameterValue

__all__ = ["ParameterFile", "ParameterValue"]
