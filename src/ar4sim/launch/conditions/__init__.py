"""The conditions of ROS 2 launch, one class per module."""

from ar4sim.launch.conditions.if_condition import IfCondition
from ar4sim.launch.conditions.launch_configuration_equals import LaunchConfigurationEquals
from ar4sim.launch.conditions.unless_condition import UnlessCondition

__all__ = ["IfCondition", "LaunchConfigurationEquals", "UnlessCondition"]
