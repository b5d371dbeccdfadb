"""Append (or prepend) a value to a path-like environment variable of the launch."""

from __future__ import annotations

import os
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


class AppendEnvironmentVariable(Action):
    """Add `value` to `name`, joined by `separator`: at the end, or at the front if `prepend`."""

    def __init__(
        self,
        name: SomeSubstitutionsType,
        value: SomeSubstitutionsType,
        *,
        prepend: bool = False,
        separator: str = os.pathsep,
        **kwargs: Any,
    ) -> None:
        super().__init__(**kwargs)
        self.__name = normalize_to_list_of_substitutions(name)
        self.__value = normalize_to_list_of_substitutions(value)
        self.__prepend = prepend
        self.__separator = separator

    def describe(self) -> str:
        """Return `AppendEnvironmentVariable(name, value)`."""
        name, value = describe_substitutions(self.__name), describe_substitutions(self.__value)
        return f"AppendEnvironmentVariable({name}, {value}, prepend={self.__prepend})"

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Extend the variable in `context.environment`."""
        name = perform_substitutions(context, self.__name)
        value = perform_substitutions(context, self.__value)
        current = context.environment.get(name, "")
        if not current:
            context.environment[name] = value
        elif self.__prepend:
            context.environment[name] = value + self.__separator + current
        else:
            context.environment[name] = current + self.__separator + value
        return None
