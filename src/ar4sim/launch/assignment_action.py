"""The base of actions that evaluate a name and a value, then store the pair in the context.

`<let name= value=>`, `<set_env name= value=>` and `<set_remap from= to=>` differ only in where
they store it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Self

from ar4sim.launch.action import Action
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


class AssignmentAction(Action):
    """Evaluate `name` and `value` (both substitutions) and hand them to `assign`."""

    def __init__(
        self, name: SomeSubstitutionsType, value: SomeSubstitutionsType, **kwargs: Any
    ) -> None:
        super().__init__(**kwargs)
        self.__name = normalize_to_list_of_substitutions(name)
        self.__value = normalize_to_list_of_substitutions(value)

    @classmethod
    def parse_name_value(cls, entity: Entity, parser: Parser) -> Self:
        """Build from the tag's required `name=` and `value=` (each subclass's `parse` calls it)."""
        return cls(
            parser.required_text(entity, "name"),
            parser.required_text(entity, "value"),
            condition=parser.parse_condition(entity),
        )

    @property
    def name(self) -> list[Substitution]:
        """Return the name, as substitutions."""
        return self.__name

    @property
    def value(self) -> list[Substitution]:
        """Return the value, as substitutions."""
        return self.__value

    def describe(self) -> str:
        """Return `ClassName(name, value)`."""
        name, value = describe_substitutions(self.__name), describe_substitutions(self.__value)
        return f"{type(self).__name__}({name}, {value})"

    def assign(self, context: LaunchContext, name: str, value: str) -> None:
        """Store the evaluated `value` under the evaluated `name`."""
        raise NotImplementedError(f"{type(self).__name__} does not say where to store its value")

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Evaluate the name, then the value, and store the pair."""
        name = perform_substitutions(context, self.__name)
        self.assign(context, name, perform_substitutions(context, self.__value))
        return None
