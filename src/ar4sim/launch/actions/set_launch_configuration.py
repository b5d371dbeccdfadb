"""`<let name= value=>`: set a launch configuration in the current scope."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.launch.action import Action
from ar4sim.launch.frontend.expose import expose_action
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.frontend.entity import Entity
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


@expose_action("let")
class SetLaunchConfiguration(Action):
    """Set configuration `name` to the evaluated `value`."""

    def __init__(
        self, name: SomeSubstitutionsType, value: SomeSubstitutionsType, **kwargs: Any
    ) -> None:
        super().__init__(**kwargs)
        self.__name = normalize_to_list_of_substitutions(name)
        self.__value = normalize_to_list_of_substitutions(value)

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> SetLaunchConfiguration:
        """Build from `<let name= value=>`."""
        return cls(
            parser.required_text(entity, "name"),
            parser.required_text(entity, "value"),
            condition=parser.parse_condition(entity),
        )

    def describe(self) -> str:
        """Return `SetLaunchConfiguration(name, value)`."""
        name, value = describe_substitutions(self.__name), describe_substitutions(self.__value)
        return f"SetLaunchConfiguration({name}, {value})"

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Set the configuration."""
        name = perform_substitutions(context, self.__name)
        context.launch_configurations[name] = perform_substitutions(context, self.__value)
        return None
