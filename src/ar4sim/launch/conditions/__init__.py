"""The conditions of ROS 2 launch, one class per module."""

from ar4sim.launch.conditions.evaluate_condition_expression_impl import (
    evaluate_condition_expression,
)
from ar4sim.launch.conditions.if_condition import IfCondition
from ar4sim.launch.conditions.invalid_condition_expression_error import (
    InvalidConditionExpressionError,
)
from ar4sim.launch.conditions.launch_configuration_equals import LaunchConfigurationEquals
from ar4sim.launch.conditions.launch_configuration_not_equals import LaunchConfigurationNotEquals
from ar4sim.launch.conditions.unless_condition import UnlessCondition

__all__ = [
    "IfCondition",
    "InvalidConditionExpressionError",
    "LaunchConfigurationEquals",
    "LaunchConfigurationNotEquals",
    "UnlessCondition",
    "evaluate_condition_expression",
]
