"""A condition that holds when a launch configuration differs from a text (or is set, for None).

Deprecated in ROS 2 in favour of `IfCondition(NotEqualsSubstitution(...))`; constructing one
warns.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.conditions.launch_configuration_equals import LaunchConfigurationEquals

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext


class LaunchConfigurationNotEquals(LaunchConfigurationEquals):
    """Holds exactly when LaunchConfigurationEquals with the same arguments does not."""

    def evaluate(self, context: LaunchContext) -> bool:
        """Return whether the configuration lacks the expected text."""
        return not super().evaluate(context)
