"""A condition that holds when a launch configuration has a given text (or is unset, for None).

Deprecated in ROS 2 in favour of `IfCondition(EqualsSubstitution(...))`; constructing one warns.
"""

from __future__ import annotations

import warnings
from typing import TYPE_CHECKING

from ar4sim.launch.condition import Condition
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType

DEPRECATION = (
    "LaunchConfigurationEquals and LaunchConfigurationNotEquals are deprecated (as in ROS 2); "
    "use IfCondition(EqualsSubstitution(LaunchConfiguration('name'), 'value')) or "
    "NotEqualsSubstitution instead"
)


class LaunchConfigurationEquals(Condition):
    """Holds when configuration `launch_configuration_name` equals `expected_value`.

    An `expected_value` of None holds when the configuration is not set at all.
    """

    def __init__(
        self,
        launch_configuration_name: str,
        expected_value: SomeSubstitutionsType | None,
    ) -> None:
        super().__init__()
        warnings.warn(DEPRECATION, UserWarning, stacklevel=2)
        self._name = launch_configuration_name
        self._expected = (
            None if expected_value is None else normalize_to_list_of_substitutions(expected_value)
        )

    def describe(self) -> str:
        """Return `LaunchConfigurationEquals(name, value)`."""
        expected = "None" if self._expected is None else describe_substitutions(self._expected)
        return f"{type(self).__name__}({self._name!r}, {expected})"

    def evaluate(self, context: LaunchContext) -> bool:
        """Return whether the configuration has the expected text."""
        actual = context.launch_configurations.get(self._name)
        if self._expected is None:
            return actual is None
        return actual == perform_substitutions(context, self._expected)
