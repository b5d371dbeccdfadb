"""A launch description: the ordered entities that generate_launch_description returns."""

from __future__ import annotations

import logging
from collections.abc import Iterable
from typing import TYPE_CHECKING

from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity

if TYPE_CHECKING:
    from ar4sim.launch.actions.declare_launch_argument import DeclareLaunchArgument
    from ar4sim.launch.actions.include_launch_description import IncludeLaunchDescription
    from ar4sim.launch.launch_context import LaunchContext


class LaunchDescription(LaunchDescriptionEntity):
    """An ordered list of entities; visiting it yields them, in order."""

    def __init__(
        self,
        initial_entities: Iterable[LaunchDescriptionEntity] | None = None,
        *,
        deprecated_reason: str | None = None,
    ) -> None:
        self.__entities = list(initial_entities or [])
        for entity in self.__entities:
            _check_entity(entity)
        self.__deprecated_reason = deprecated_reason

    @property
    def entities(self) -> list[LaunchDescriptionEntity]:
        """Return the entities, in order."""
        return self.__entities

    @property
    def deprecated(self) -> bool:
        """Return whether the description was declared deprecated."""
        return self.__deprecated_reason is not None

    @property
    def deprecated_reason(self) -> str | None:
        """Return why the description is deprecated, or None when it is not."""
        return self.__deprecated_reason

    def add_entity(self, entity: LaunchDescriptionEntity) -> None:
        """Append `entity`."""
        _check_entity(entity)
        self.__entities.append(entity)

    def add_action(self, action: LaunchDescriptionEntity) -> None:
        """Append `action` (same as add_entity)."""
        self.add_entity(action)

    def describe(self) -> str:
        """Return a one-line description."""
        return "LaunchDescription"

    def describe_sub_entities(self) -> list[LaunchDescriptionEntity]:
        """Return the entities."""
        return list(self.__entities)

    def visit(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Return the entities, to be visited in order; warn first if deprecated."""
        if self.__deprecated_reason is not None:
            path = context.get_locals_as_dict().get("current_launch_file_path")
            if path is not None:
                message = f"launch file [{path}] is deprecated: {self.__deprecated_reason}"
            else:
                message = f"deprecated launch description: {self.__deprecated_reason}"
            # A context that is not a running service's has no runtime: use the launch logger.
            runtime = getattr(context, "runtime", None)
            logger = runtime.logger if runtime is not None else logging.getLogger("launch")
            logger.warning(message)
        return list(self.__entities)

    def get_launch_arguments(
        self, conditional_inclusion: bool = False
    ) -> list[DeclareLaunchArgument]:
        """Return the launch arguments declared here and in what this includes (see below)."""
        return [
            argument
            for argument, _ in self.get_launch_arguments_with_include_launch_description_actions(
                conditional_inclusion
            )
        ]

    def get_launch_arguments_with_include_launch_description_actions(
        self, conditional_inclusion: bool = False
    ) -> list[tuple[DeclareLaunchArgument, list[IncludeLaunchDescription] | None]]:
        """Return each declared argument with the includes it sits under (None: at top level).

        Nested entities count (groups, handlers, the descriptions of includes whose file loads
        without a context); the first declaration of a name wins. An argument under a condition
        is marked `conditionally_included`. Nothing after a `ResetLaunchConfigurations` counts:
        top-level arguments no longer reach it.
        """
        from ar4sim.launch.actions.declare_launch_argument import DeclareLaunchArgument
        from ar4sim.launch.actions.include_launch_description import IncludeLaunchDescription
        from ar4sim.launch.actions.reset_launch_configurations import ResetLaunchConfigurations

        found: list[tuple[DeclareLaunchArgument, list[IncludeLaunchDescription] | None]] = []

        def walk(
            entities: Iterable[LaunchDescriptionEntity],
            conditional: bool,
            includes: list[IncludeLaunchDescription] | None,
        ) -> None:
            for entity in entities:
                if isinstance(entity, DeclareLaunchArgument):
                    if all(entity.name != other.name for other, _ in found):
                        entity._conditionally_included = conditional or entity.condition is not None
                        found.append((entity, includes))
                if isinstance(entity, ResetLaunchConfigurations):
                    return
                inner = includes
                if isinstance(entity, IncludeLaunchDescription):
                    inner = [*(includes or []), entity]
                walk(entity.describe_sub_entities(), conditional, inner)
                for _reason, sub in entity.describe_conditional_sub_entities():
                    walk(sub, True, inner)

        walk(self.__entities, conditional_inclusion, None)
        return found


def _check_entity(entity: object) -> None:
    if not isinstance(entity, LaunchDescriptionEntity):
        raise TypeError(
            f"a LaunchDescription holds actions and descriptions, got {type(entity).__name__}: "
            f"{entity!r}"
        )
