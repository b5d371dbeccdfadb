"""A parameter's value with an explicit type, evaluated when the node starts."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.launch.errors import LaunchError
from ar4sim.launch.substitutions.text_substitution import TextSubstitution
from ar4sim.launch.utilities.type_utils import (
    AllowedTypesTuple,
    normalize_typed_substitution,
    perform_typed_substitution,
)

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext

_VALID_TYPES = "None, str, int, float, bool, List[str], List[int], List[float], List[bool]"


class ParameterValueError(LaunchError, ValueError):
    """A parameter's value or value_type is not valid (a ValueError, as launch_ros raises)."""


def check_value_type(value_type: Any, where: str) -> None:
    """Raise ParameterValueError naming `where` when `value_type` is not one a parameter has."""
    if value_type is not None and value_type not in AllowedTypesTuple:
        raise ParameterValueError(
            f"{where}: value_type {value_type!r} is not valid; valid: {_VALID_TYPES}"
        )


class ParameterValue:
    """`value` (substitutions, a plain value or a list) read as `value_type`; None: YAML rules.

    `ParameterValue(Command([...]), value_type=str)` keeps a URDF as text where YAML reading
    could misread it. Once evaluated, `value` is the evaluated value.
    """

    def __init__(self, value: Any, *, value_type: Any = None) -> None:
        check_value_type(value_type, "ParameterValue")
        if isinstance(value, str) and value_type not in (None, str):
            # Text for another type is read when evaluated ('TRUE' as a bool), like a substitution.
            value = TextSubstitution(text=value)
        self.__value = normalize_typed_substitution(value, value_type)
        self.__value_type = value_type
        self.__evaluated: Any = None

    @property
    def value(self) -> Any:
        """Return the evaluated value once evaluated, else the normalized one."""
        return self.__value if self.__evaluated is None else self.__evaluated

    @property
    def value_type(self) -> Any:
        """Return the type asked for (None: YAML rules)."""
        return self.__value_type

    def evaluate(self, context: LaunchContext) -> Any:
        """Return the typed value (ValueError when the evaluated text is not a `value_type`)."""
        try:
            self.__evaluated = perform_typed_substitution(context, self.__value, self.__value_type)
        except ValueError as exc:
            kind = getattr(self.__value_type, "__name__", str(self.__value_type))
            raise ParameterValueError(f"parameter value is not a {kind}: {exc}") from exc
        return self.__evaluated

    def __str__(self) -> str:
        return (
            f"launch_ros.description.ParameterValue(value={self.value}, "
            f"value_type={self.value_type})"
        )

    def __repr__(self) -> str:
        return f"ParameterValue({self.value!r}, value_type={self.value_type!r})"
