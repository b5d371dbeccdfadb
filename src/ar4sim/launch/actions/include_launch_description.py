"""`<include file=>`: load another launch file and visit its description with given arguments."""

from __future__ import annotations

import os
from collections.abc import Iterable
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
    from ar4sim.launch.launch_description import LaunchDescription
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
    from ar4sim.launch.launch_description_sources.launch_description_source import (
        LaunchDescriptionSource,
    )
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


@expose_action("include")
class IncludeLaunchDescription(Action):
    """Visit the description `launch_description_source` loads, with `launch_arguments` set.

    The included file runs in a scope of its own: the arguments given to it, and whatever it
    sets, do not leak into the including file.
    """

    def __init__(
        self,
        launch_description_source: LaunchDescriptionSource | LaunchDescription,
        *,
        launch_arguments: Iterable[tuple[SomeSubstitutionsType, SomeSubstitutionsType]]
        | None = None,
        **kwargs: Any,
    ) -> None:
        super().__init__(**kwargs)
        from ar4sim.launch.launch_description import LaunchDescription
        from ar4sim.launch.launch_description_sources.launch_description_source import (
            LaunchDescriptionSource,
        )

        if isinstance(launch_description_source, LaunchDescription):
            launch_description_source = LaunchDescriptionSource(launch_description_source)
        self.__source = launch_description_source
        self.__arguments = [
            (normalize_to_list_of_substitutions(k), normalize_to_list_of_substitutions(v))
            for k, v in (launch_arguments or [])
        ]

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> IncludeLaunchDescription:
        """Build from `<include file=>` with `<arg name= value=>` children."""
        from ar4sim.launch.launch_description_sources.any_launch_description_source import (
            AnyLaunchDescriptionSource,
        )

        arguments = []
        for arg in entity.get_children("arg"):
            arguments.append(
                (parser.required_text(arg, "name"), parser.required_text(arg, "value"))
            )
            arg.assert_entity_completely_parsed()
        return cls(
            AnyLaunchDescriptionSource(parser.required_text(entity, "file")),
            launch_arguments=arguments,
            condition=parser.parse_condition(entity),
        )

    @property
    def launch_description_source(self) -> LaunchDescriptionSource:
        """Return the source of the included description."""
        return self.__source

    @property
    def launch_arguments(self) -> list[tuple[list[Any], list[Any]]]:
        """Return the (name, value) pairs passed to the included file."""
        return self.__arguments

    def describe(self) -> str:
        """Return `IncludeLaunchDescription(source, launch_arguments={…})`."""
        args = ", ".join(
            f"{describe_substitutions(k)}: {describe_substitutions(v)}" for k, v in self.__arguments
        )
        return f"IncludeLaunchDescription({self.__source.describe()}, launch_arguments={{{args}}})"

    def describe_sub_entities(self) -> list[LaunchDescriptionEntity]:
        """Return the included description when it loads without a context, else nothing."""
        loaded = self.__source.try_get_launch_description_without_context()
        return [loaded] if loaded is not None else []

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Load the description; return it between a scope's push and pop."""
        from ar4sim.launch.actions.pop_launch_configurations import PopLaunchConfigurations
        from ar4sim.launch.actions.pop_launch_file_locals import PopLocals
        from ar4sim.launch.actions.push_launch_configurations import PushLaunchConfigurations
        from ar4sim.launch.actions.push_launch_file_locals import PushLocals
        from ar4sim.launch.actions.set_launch_configuration import SetLaunchConfiguration

        # Argument values are evaluated in the including scope, before the included one opens.
        evaluated = [
            (perform_substitutions(context, k), perform_substitutions(context, v))
            for k, v in self.__arguments
        ]
        description = self.__source.get_launch_description(context)
        location = self.__source.location
        set_locals = _SetLaunchFileLocals(location) if location else None
        if context.runtime is not None:
            context.runtime.logger.debug(f"including {location or 'a launch description'}")
        return [
            PushLaunchConfigurations(),
            PushLocals(),
            *([set_locals] if set_locals else []),
            *(SetLaunchConfiguration(k, v) for k, v in evaluated),
            description,
            PopLocals(),
            PopLaunchConfigurations(),
        ]


class _SetLaunchFileLocals(Action):
    """Record the file being visited, for ThisLaunchFile and ThisLaunchFileDir."""

    def __init__(self, path: str) -> None:
        super().__init__()
        self.__path = os.path.abspath(path)

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Set the file's path and folder in the context locals."""
        context.extend_locals(
            {
                "current_launch_file_path": self.__path,
                "current_launch_file_directory": os.path.dirname(self.__path),
            }
        )
        return None
