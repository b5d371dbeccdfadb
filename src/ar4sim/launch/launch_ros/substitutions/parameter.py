"""`$(param name [default])`: the value SetParameter gave `name` in this scope, as text."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any

from ar4sim.launch.errors import SubstitutionFailure
from ar4sim.launch.frontend.expose import expose_substitution
from ar4sim.launch.launch_ros.actions.set_parameter import GLOBAL_PARAMS
from ar4sim.launch.substitution import Substitution
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


@expose_substitution("param")
class Parameter(Substitution):
    """The value of scoped parameter `name` (set by SetParameter), else `default`.

    Raises SubstitutionFailure when the parameter is not set and there is no default.
    """

    def __init__(self, name: SomeSubstitutionsType, *, default: Any = None) -> None:
        super().__init__()
        self.__name = normalize_to_list_of_substitutions(name)
        self.__default: list[Substitution] | None = None
        if default is not None:
            items = (
                default
                if isinstance(default, Iterable) and not isinstance(default, str)
                else [default]
            )
            # A plain value (2, True) becomes its text: the substitution's result is text.
            self.__default = normalize_to_list_of_substitutions(
                [item if isinstance(item, str | Substitution) else str(item) for item in items]
            )

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> Parameter:
        """Build from `$(param name)` or `$(param name default)`."""
        if len(data) not in (1, 2):
            raise TypeError(f"$(param) takes a name and an optional default, got {len(data)}")
        if len(data) == 2:
            return cls(list(data[0]), default=list(data[1]))
        return cls(list(data[0]))

    @property
    def name(self) -> list[Substitution]:
        """Return the parameter name, as substitutions."""
        return self.__name

    def describe(self) -> str:
        """Return `Parameter(name=…)`."""
        return f"Parameter(name={describe_substitutions(self.__name)})"

    def perform(self, context: LaunchContext) -> str:
        """Return the parameter's value as text (the last one set wins)."""
        name = perform_substitutions(context, self.__name)
        found: list[Any] = [
            value
            for entry in context.launch_configurations.get(GLOBAL_PARAMS, [])
            if isinstance(entry, tuple) and entry[0] == name
            for value in entry[1:2]
        ]
        if found:
            return str(found[-1])
        if self.__default is None:
            raise SubstitutionFailure(
                f"parameter '{name}' not found: no SetParameter gave it a value in this scope, "
                "and the substitution has no default"
            )
        return perform_substitutions(context, self.__default)
