"""`<unset_env name=>`: remove an environment variable from the launch environment."""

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
    from ar4sim.launch.substitution import Substitution


@expose_action("unset_env")
class UnsetEnvironmentVariable(Action):
    """Remove `name` from the environment that later processes get (absent: nothing happens)."""

    def __init__(self, name: SomeSubstitutionsType, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.__name = normalize_to_list_of_substitutions(name)

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> UnsetEnvironmentVariable:
        """Build from `<unset_env name=>`."""
        return cls(parser.required_text(entity, "name"), condition=parser.parse_condition(entity))

    @property
    def name(self) -> list[Substitution]:
        """Return the variable's name, as substitutions."""
        return self.__name

    def describe(self) -> str:
        """Return `UnsetEnvironmentVariable(name)`."""
        return f"UnsetEnvironmentVariable({describe_substitutions(self.__name)})"

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Remove the variable."""
        context.environment.pop(perform_substitutions(context, self.__name), None)
        return None
