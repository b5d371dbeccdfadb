"""The base of actions that give an evaluated name an evaluated value in a mapping of the context.

`<let name= value=>` and `<set_env name= value=>` differ only in the mapping they write to.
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


class AssignmentAction(Action):
    """Set `name` to `value` (both substitutions) in the mapping that `target` returns."""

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

    def describe(self) -> str:
        """Return `ClassName(name, value)`."""
        name, value = describe_substitutions(self.__name), describe_substitutions(self.__value)
        return f"{type(self).__name__}({name}, {value})"

    def target(self, context: LaunchContext) -> dict[str, Any]:
        """Return the mapping of `context` that this action writes to."""
        raise NotImplementedError(f"{type(self).__name__} names no mapping to write to")

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Evaluate the name, then the value, and store the value under the name."""
        name = perform_substitutions(context, self.__name)
        self.target(context)[name] = perform_substitutions(context, self.__value)
        return None
