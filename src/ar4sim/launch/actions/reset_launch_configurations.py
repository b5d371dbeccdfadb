"""`<reset>`: clear the launch configurations, keeping only the ones given."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.launch.action import Action
from ar4sim.launch.frontend.expose import expose_action
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.frontend.entity import Entity
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


@expose_action("reset")
class ResetLaunchConfigurations(Action):
    """Replace every launch configuration with `launch_configurations`.

    The kept values are evaluated before the clearing, so that `$(var x)` can carry a value
    through it (a group that does not forward uses this).
    """

    def __init__(
        self,
        launch_configurations: dict[SomeSubstitutionsType, SomeSubstitutionsType] | None = None,
        **kwargs: Any,
    ) -> None:
        super().__init__(**kwargs)
        self.__keep = [
            (normalize_to_list_of_substitutions(k), normalize_to_list_of_substitutions(v))
            for k, v in (launch_configurations or {}).items()
        ]

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> ResetLaunchConfigurations:
        """Build from `<reset>` with `<keep name= value=>` children."""
        keep: dict[SomeSubstitutionsType, SomeSubstitutionsType] = {}
        for kept in entity.get_children("keep"):
            keep[tuple(parser.required_text(kept, "name"))] = parser.required_text(kept, "value")
            kept.assert_entity_completely_parsed()
        return cls(keep, condition=parser.parse_condition(entity))

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Clear, then set the kept configurations."""
        kept = {
            perform_substitutions(context, k): perform_substitutions(context, v)
            for k, v in self.__keep
        }
        context.launch_configurations.clear()
        context.launch_configurations.update(kept)
        return None
