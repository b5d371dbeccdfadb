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

    As in ROS 2 Jazzy, the included file runs in the including file's scope: the arguments
    given to it, and whatever it sets, stay set after it. A `GroupAction` (scoped by default)
    around the include keeps them in.
    """

    def __init__(
        self,
        launch_description_source: LaunchDescriptionSource
        | LaunchDescription
        | SomeSubstitutionsType,
        *,
        launch_arguments: Iterable[tuple[SomeSubstitutionsType, SomeSubstitutionsType]]
        | None = None,
        **kwargs: Any,
    ) -> None:
        super().__init__(**kwargs)
        from ar4sim.launch.launch_description import LaunchDescription
        from ar4sim.launch.launch_description_sources.any_launch_description_source import (
            AnyLaunchDescriptionSource,
        )
        from ar4sim.launch.launch_description_sources.launch_description_source import (
            LaunchDescriptionSource,
        )

        if isinstance(launch_description_source, LaunchDescription):
            launch_description_source = LaunchDescriptionSource(launch_description_source)
        elif not isinstance(launch_description_source, LaunchDescriptionSource):
            # A path (text or substitutions): the file's extension picks the loader.
            launch_description_source = AnyLaunchDescriptionSource(launch_description_source)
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

    def get_sub_entities(self) -> list[LaunchDescriptionEntity]:
        """Return the included description when it loads without a context, else nothing."""
        loaded = self.__source.try_get_launch_description_without_context()
        return [loaded] if loaded is not None else []

    def _try_get_arguments_names_without_context(self) -> list[str] | None:
        """Return the names of the arguments this include passes, if known without a context."""
        from ar4sim.launch.launch_context import LaunchContext

        try:
            context = LaunchContext()
            return [perform_substitutions(context, name) for name, _ in self.__arguments]
        except Exception:
            return None

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Load the description; return the arguments' settings, then the description.

        As in ROS 2, the include opens no scope: the arguments it sets stay set after it (put
        it in a `GroupAction`, scoped by default, to keep them in). The arguments are set by
        `SetLaunchConfiguration` actions visited in order, so a value may use an earlier one.
        """
        from ar4sim.launch.actions.set_launch_configuration import SetLaunchConfiguration

        description = self.__source.get_launch_description(context)
        names = [perform_substitutions(context, name) for name, _ in self.__arguments]
        self.__check_required_arguments(description, names)
        location = self.__source.location
        _set_launch_file_locals(context, location)
        if context.runtime is not None:
            shown = location if self.__source.has_file else "a launch description"
            context.runtime.logger.debug(f"including {shown}")
        return [*(SetLaunchConfiguration(k, v) for k, v in self.__arguments), description]

    def __check_required_arguments(self, description: LaunchDescription, given: list[str]) -> None:
        """Raise when the description requires an argument nobody on the way passes.

        As in ROS 2, a value set in the including file does not count: a required argument
        must be passed by this include, or by an include nested between it and the declaration.
        """
        from ar4sim.launch.errors import InvalidLaunchArgumentError

        declared = description.get_launch_arguments_with_include_launch_description_actions()
        for argument, includes in declared:
            if argument.conditionally_included or argument.default_value is not None:
                continue
            names = list(given)
            for include in includes or []:
                names.extend(include._try_get_arguments_names_without_context() or [])
            if argument.name not in names:
                raise InvalidLaunchArgumentError(
                    f"Included launch description missing required argument '{argument.name}' "
                    f"(description: '{argument.description}'), given: [{', '.join(names)}]"
                    f"; pass it in launch_arguments of {self.describe()}"
                )


def _set_launch_file_locals(context: LaunchContext, location: str) -> None:
    """Record the file being visited, for ThisLaunchFile and ThisLaunchFileDir."""
    path = os.path.abspath(location)
    # A location that is no file ('<script>') stands for its own folder, as in ROS 2.
    folder = os.path.dirname(path) if os.path.exists(path) else location
    context.extend_locals(
        {"current_launch_file_path": path, "current_launch_file_directory": folder}
    )
