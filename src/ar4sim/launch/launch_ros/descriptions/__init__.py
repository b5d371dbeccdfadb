"""`launch_ros.descriptions`: ComposableNode and the parameter descriptions."""

from ar4sim.launch.launch_ros.descriptions.composable_node import ComposableNode
from ar4sim.launch.launch_ros.parameter_descriptions import (
    Parameter,
    ParameterFile,
    ParameterValue,
)

__all__ = ["ComposableNode", "Parameter", "ParameterFile", "ParameterValue"]
