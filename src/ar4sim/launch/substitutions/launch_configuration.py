"""`$(var name)`: the value of a launch argument or SetLaunchConfiguration."""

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


@expose_substitution("var")
class LaunchConfiguration(Substitution):
    """The text of launch configuration `variable_name`, or `default` when it is unset."""

    def __init__(
        self,
        variable_name: SomeSubstitutionsType,
        *,
        default: SomeSubstitutionsType | None = None,
    ) -> None:
        super().__init__()
        self.__name = normalize_to_list_of_substitutions(variable_name)
        self.__default = None if default is None else normalize_to_list_of_substitutions(default)

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> LaunchConfiguration:
        """Build from `$(var name [default])`."""
        if len(data) not in (1, 2):
            raise ValueError("$(var) takes a name and an optional default")
        return cls(list(data[0]), default=list(data[1]) if len(data) == 2 else None)

    @property
    def variable_name(self) -> list[Substitution]:
        """Return the name, as substitutions."""
        return self.__name

    @property
    def default(self) -> list[Substitution] | None:
        """Return the default, as substitutions, or None when there is none."""
        return self.__default

    def describe(self) -> str:
        """Return `LaunchConfig('name')`."""
        return f"LaunchConfig({describe_substitutions(self.__name)})"

    def perform(self, context: LaunchContext) -> str:
        """Return the configuration's text; raise SubstitutionFailure when unset, no default."""
        name = perform_substitutions(context, self.__name)
        if name in context.launch_configurations:
            return context.launch_configurations[name]
        if self.__default is not None:
            return perform_substitutions(context, self.__default)
        known = ", ".join(sorted(context.launch_configurations)) or "(none)"
        raise SubstitutionFailure(
            f"launch configuration '{name}' does not exist; set now: {known} "
            f"(declare it with DeclareLaunchArgument or pass {name}:=VALUE)"
        )
