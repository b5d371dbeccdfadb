"""Parameter descriptions of launch_ros: Parameter, ParameterFile and ParameterValue."""

from ar4sim.launch.launch_ros.parameter_descriptions.parameter import Parameter
from ar4sim.launch.launch_ros.parameter_descriptions.parameter_file import ParameterFile
from ar4sim.launch.launch_ros.parameter_descriptions.parameter_value import ParameterValue

__all__ = ["Parameter", "ParameterFile", "ParameterValue"]
