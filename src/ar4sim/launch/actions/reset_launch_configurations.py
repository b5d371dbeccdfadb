"""Clear the launch configurations, keeping only the ones given (a non-forwarding group)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.action import Action
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


class ResetLaunchConfigurations(Action):
    """Replace every launch configuration with `launch_configurations` (evaluated first)."""

    def __init__(
        self,
        launch_configurations: dict[SomeSubstitutionsType, SomeSubstitutionsType] | None = None,
    ) -> None:
        super().__init__()
        self.__keep = [
            (normalize_to_list_of_substitutions(k), normalize_to_list_of_substitutions(v))
            for k, v in (launch_configurations or {}).items()
        ]

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Clear, then set the kept configurations."""
        kept = {
            perform_substitutions(context, k): perform_substitutions(context, v)
            for k, v in self.__keep
        }
        context.launch_configurations.clear()
        context.launch_configurations.update(kept)
        return None
