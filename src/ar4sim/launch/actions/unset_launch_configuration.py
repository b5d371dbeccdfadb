"""Remove a launch configuration from the current scope."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.launch.action import Action
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType
    from ar4sim.launch.substitution import Substitution


class UnsetLaunchConfiguration(Action):
    """Forget configuration `name` (absent: nothing happens)."""

    def __init__(self, name: SomeSubstitutionsType, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.__name = normalize_to_list_of_substitutions(name)

    @property
    def name(self) -> list[Substitution]:
        """Return the configuration's name, as substitutions."""
        return self.__name

    def describe(self) -> str:
        """Return `UnsetLaunchConfiguration(name)`."""
        return f"UnsetLaunchConfiguration({describe_substitutions(self.__name)})"

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Remove the configuration."""
        context.launch_configurations.pop(perform_substitutions(context, self.__name), None)
        return None
