"""Declare a launch argument: its default, description and allowed choices."""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING, Any

from ar4sim.launch.action import Action
from ar4sim.launch.errors import InvalidLaunchArgumentError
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


def format_choices(choices: Iterable[str]) -> str:
    """Return choices as the error message lists them: `mk1, mk2, mk3`."""
    return ", ".join(choices)


@expose_action("arg")
class DeclareLaunchArgument(Action):
    """Declare argument `name`; visiting sets its default when not given and checks choices."""

    def __init__(
        self,
        name: str,
        *,
        default_value: SomeSubstitutionsType | None = None,
        description: str | None = None,
        choices: Iterable[str] | None = None,
        **kwargs: Any,
    ) -> None:
        super().__init__(**kwargs)
        if not isinstance(name, str) or not name:
            raise TypeError(f"a launch argument's name is non-empty text, got {name!r}")
        self.__name = name
        self.__default = (
            None if default_value is None else normalize_to_list_of_substitutions(default_value)
        )
        self.__choices = None if choices is None else [str(c) for c in choices]
        if self.__choices is not None and not self.__choices:
            raise ValueError(
                f"launch argument '{name}' has an empty list of choices; pass choices=None "
                "to allow any value"
            )
        if (
            self.__choices is not None
            and isinstance(default_value, str)
            and default_value not in self.__choices
        ):
            # Only a plain-text default can be checked before the launch runs.
            raise InvalidLaunchArgumentError(
                f"launch argument '{name}': provided default_value '{default_value}' is not in "
                f"provided choices {self.__choices}"
            )
        if description is None:
            self.__description = (
                "no description given" if self.__choices is None else f"One of: {self.__choices}"
            )
        else:
            self.__description = description
            if self.__choices is not None:
                sep = "" if description.endswith(".") else "."
                self.__description += f"{sep} Valid choices are: {self.__choices}"
        self._conditionally_included = False
        """Set by LaunchDescription.get_launch_arguments when a condition guards it."""

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> DeclareLaunchArgument:
        """Build from `<arg name= default= description=>` with `<choice value=>` children.

        The seed's dialect lists the choices as text: `<allowed_values>mk1 mk2</allowed_values>`.
        """
        choices: list[str] | None = None
        for choice in entity.get_children("choice"):
            choices = (choices or []) + [choice.get_attr("value")]
            choice.assert_entity_completely_parsed()
        for allowed in entity.get_children("allowed_values"):
            choices = (choices or []) + (allowed.text or "").split()
            allowed.assert_entity_completely_parsed()
        return cls(
            entity.get_attr("name"),
            default_value=parser.text(entity, "default", optional=True),
            description=entity.get_attr("description", optional=True),
            choices=choices,
            condition=parser.parse_condition(entity),
        )

    @property
    def name(self) -> str:
        """Return the argument's name."""
        return self.__name

    @property
    def default_value(self) -> list[Any] | None:
        """Return the default as substitutions, or None when the argument is required."""
        return self.__default

    @property
    def description(self) -> str:
        """Return the description, with the valid choices appended when there are any."""
        return self.__description

    @property
    def conditionally_included(self) -> bool:
        """Return whether the last get_launch_arguments found this argument under a condition."""
        return self._conditionally_included

    @property
    def choices(self) -> list[str] | None:
        """Return the allowed values, or None when any value is allowed."""
        return self.__choices

    def describe(self) -> str:
        """Return `DeclareLaunchArgument('name', default=…, choices=[…])`."""
        parts = [repr(self.__name)]
        if self.__default is not None:
            parts.append(f"default={describe_substitutions(self.__default)}")
        if self.__choices is not None:
            parts.append(f"choices={self.__choices}")
        return f"DeclareLaunchArgument({', '.join(parts)})"

    def check_value(self, value: str) -> None:
        """Raise InvalidLaunchArgumentError when `value` is not one of the choices."""
        if self.__choices is not None and value not in self.__choices:
            raise InvalidLaunchArgumentError(
                f"argument '{self.__name}' got '{value}', which is not one of its choices; "
                f"valid choices are: {format_choices(self.__choices)}"
                + (f" (declared at {self.source_location})" if self.source_location else "")
            )

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Set the default when the argument was not given; check the value against choices."""
        if self.__name not in context.launch_configurations:
            if self.__default is None:
                raise InvalidLaunchArgumentError(
                    f"Required launch argument '{self.__name}' (description: "
                    f"'{self.__description}') was not provided; pass {self.__name}:=VALUE"
                )
            context.launch_configurations[self.__name] = perform_substitutions(
                context, self.__default
            )
        value = str(context.launch_configurations[self.__name])
        self.check_value(value)
        if context.runtime is not None:
            context.runtime.logger.debug(f"launch argument {self.__name} = '{value}'")
        return None
