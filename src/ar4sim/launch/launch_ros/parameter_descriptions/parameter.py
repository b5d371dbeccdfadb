"""One named ROS parameter with its (optionally typed) value: `Parameter('rate', 10)`."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.launch.launch_ros.parameter_descriptions.parameter_value import ParameterValue
from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType_types_tuple
from ar4sim.launch.utilities.ensure_argument_type_impl import ensure_argument_type
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


class Parameter:
    """Parameter `name` with `value`, coerced to `value_type` (None: YAML rules) when evaluated.

    Evaluating once fixes the rule: later evaluations return the same (name, value), and
    `name`/`value` then read as the evaluated text and value.
    """

    def __init__(self, name: SomeSubstitutionsType, value: Any, *, value_type: Any = None) -> None:
        ensure_argument_type(name, SomeSubstitutionsType_types_tuple, "name", "Parameter")
        self.__name = normalize_to_list_of_substitutions(name)
        self.__value = ParameterValue(value, value_type=value_type)
        self.__rule: tuple[str, Any] | None = None

    @property
    def name(self) -> Any:
        """Return the evaluated name once evaluated, else its substitutions."""
        return self.__name if self.__rule is None else self.__rule[0]

    @property
    def value(self) -> Any:
        """Return the value (evaluated once evaluated)."""
        return self.__value.value

    @property
    def value_type(self) -> Any:
        """Return the type asked for (None: YAML rules)."""
        return self.__value.value_type

    def evaluate(self, context: LaunchContext) -> tuple[str, Any]:
        """Return (name, value), evaluated the first time only."""
        if self.__rule is None:
            name = perform_substitutions(context, self.__name)
            self.__rule = (name, self.__value.evaluate(context))
        return self.__rule

    def __str__(self) -> str:
        return (
            f"launch_ros.description.Parameter(name={self.name}, value={self.value}, "
            f"value_type={self.value_type})"
        )
