"""`$(env NAME [default])`: the value of an environment variable of the launch."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from ar4sim.launch.errors import SubstitutionFailure
from ar4sim.launch.frontend.expose import expose_substitution
from ar4sim.launch.substitution import Substitution
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


@expose_substitution("env")
class EnvironmentVariable(Substitution):
    """The launch environment's value of `name`, or `default_value` when unset."""

    def __init__(
        self,
        name: SomeSubstitutionsType,
        *,
        default_value: SomeSubstitutionsType | None = None,
    ) -> None:
        super().__init__()
        self.__name = normalize_to_list_of_substitutions(name)
        self.__default = (
            None if default_value is None else normalize_to_list_of_substitutions(default_value)
        )

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> EnvironmentVariable:
        """Build from `$(env NAME [default])`."""
        if len(data) not in (1, 2):
            raise ValueError("$(env) takes a name and an optional default")
        return cls(list(data[0]), default_value=list(data[1]) if len(data) == 2 else None)

    @property
    def name(self) -> list[Substitution]:
        """Return the variable name, as substitutions."""
        return self.__name

    @property
    def default_value(self) -> list[Substitution] | None:
        """Return the default, as substitutions, or None when there is none."""
        return self.__default

    def describe(self) -> str:
        """Return `EnvVar(name)`."""
        return f"EnvVar({describe_substitutions(self.__name)})"

    def perform(self, context: LaunchContext) -> str:
        """Return the value; raise SubstitutionFailure when unset and no default."""
        name = perform_substitutions(context, self.__name)
        if name in context.environment:
            return context.environment[name]
        if self.__default is not None:
            return perform_substitutions(context, self.__default)
        raise SubstitutionFailure(
            f"environment variable '{name}' does not exist "
            f"(give a default: $(env {name} DEFAULT), or default_value=...)"
        )
