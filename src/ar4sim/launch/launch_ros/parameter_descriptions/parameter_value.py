"""A parameter's value with an explicit type, evaluated when the node starts."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.launch.errors import LaunchError
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext

_TYPES: dict[Any, Any] = {str: str, int: int, float: float, bool: None}


class ParameterValue:
    """`value` (substitutions or a plain value) read as `value_type`; None reads it as YAML.

    `ParameterValue(Command([...]), value_type=str)` keeps a URDF as text where YAML reading
    could misread it.
    """

    def __init__(self, value: Any, *, value_type: Any = None) -> None:
        if value_type is not None and value_type not in _TYPES:
            raise LaunchError(
                f"ParameterValue value_type {value_type!r} is not valid; valid: str, int, float, "
                "bool or None"
            )
        self.value = value
        self.value_type = value_type

    def evaluate(self, context: LaunchContext) -> Any:
        """Return the typed value."""
        from ar4sim.launch.launch_ros.parameters import evaluate_parameter_value
        from ar4sim.launch.utilities.truth import parse_truth

        if self.value_type is None:
            return evaluate_parameter_value(context, self.value, "ParameterValue")
        if isinstance(self.value, bool | int | float) and not isinstance(self.value, str):
            text = str(self.value)
        else:
            text = perform_substitutions(context, normalize_to_list_of_substitutions(self.value))
        try:
            if self.value_type is bool:
                return parse_truth(text, "ParameterValue")
            return self.value_type(text)
        except ValueError as exc:
            raise LaunchError(
                f"parameter value '{text}' is not a {self.value_type.__name__}: {exc}"
            ) from exc

    def __repr__(self) -> str:
        return f"ParameterValue({self.value!r}, value_type={self.value_type!r})"
