"""`<append_env name= value=>`: append (or prepend) to a path-like environment variable."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any

from ar4sim.launch.action import Action
from ar4sim.launch.frontend.expose import expose_action
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions
from ar4sim.launch.utilities.type_utils import (
    normalize_typed_substitution,
    perform_typed_substitution,
)

if TYPE_CHECKING:
    from ar4sim.launch.frontend.entity import Entity
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType
    from ar4sim.launch.substitution import Substitution
    from ar4sim.launch.utilities.type_utils import NormalizedValueType


@expose_action("append_env")
class AppendEnvironmentVariable(Action):
    """Add `value` to `name`, joined by `separator`: at the end, or at the front if `prepend`.

    A variable not yet set is set to `value`. Every argument may be substitutions; `prepend`
    evaluates to a boolean the way YAML reads one ("true", "yes", "false", ...).
    """

    def __init__(
        self,
        name: SomeSubstitutionsType,
        value: SomeSubstitutionsType,
        prepend: bool | SomeSubstitutionsType = False,
        separator: SomeSubstitutionsType = os.pathsep,
        **kwargs: Any,
    ) -> None:
        super().__init__(**kwargs)
        self.__name = normalize_to_list_of_substitutions(name)
        self.__value = normalize_to_list_of_substitutions(value)
        self.__prepend = normalize_typed_substitution(prepend, bool)
        self.__separator = normalize_to_list_of_substitutions(separator)

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> AppendEnvironmentVariable:
        """Build from `<append_env name= value= prepend= separator=>`."""
        # A literal boolean stays one; text with substitutions is evaluated when executed.
        prepend = entity.get_attr("prepend", data_type=bool, optional=True, can_be_str=True)
        if prepend is not None:
            prepend = parser.parse_if_substitutions(prepend)
        separator = parser.text(entity, "separator", optional=True)
        return cls(
            parser.required_text(entity, "name"),
            parser.required_text(entity, "value"),
            prepend=False if prepend is None else prepend,
            separator=os.pathsep if separator is None else separator,
            condition=parser.parse_condition(entity),
        )

    @property
    def name(self) -> list[Substitution]:
        """Return the variable's name, as substitutions."""
        return self.__name

    @property
    def value(self) -> list[Substitution]:
        """Return the value to add, as substitutions."""
        return self.__value

    @property
    def prepend(self) -> NormalizedValueType:
        """Return the prepend flag: a bool, or substitutions evaluated to one."""
        return self.__prepend

    @property
    def separator(self) -> list[Substitution]:
        """Return the separator, as substitutions."""
        return self.__separator

    def describe(self) -> str:
        """Return `AppendEnvironmentVariable(name, value, prepend=…)`."""
        name, value = describe_substitutions(self.__name), describe_substitutions(self.__value)
        return f"AppendEnvironmentVariable({name}, {value}, prepend={self.__prepend})"

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Extend the variable in `context.environment`."""
        name = perform_substitutions(context, self.__name)
        value = perform_substitutions(context, self.__value)
        prepend = perform_typed_substitution(context, self.__prepend, bool)
        separator = perform_substitutions(context, self.__separator)
        current = context.environment.get(name)
        if current is None:
            context.environment[name] = value
        elif prepend:
            context.environment[name] = value + separator + current
        else:
            context.environment[name] = current + separator + value
        return None
