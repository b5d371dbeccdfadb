"""A launch description: the ordered entities that generate_launch_description returns."""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity

if TYPE_CHECKING:
    from ar4sim.launch.actions.declare_launch_argument import DeclareLaunchArgument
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
        self.deprecated_reason = deprecated_reason

    @property
    def entities(self) -> list[LaunchDescriptionEntity]:
        """Return the entities, in order."""
        return self.__entities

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
        """Return the entities, to be visited in order."""
        if self.deprecated_reason is not None and context.runtime is not None:
            context.runtime.logger.warning(
                f"deprecated launch description: {self.deprecated_reason}"
            )
        return list(self.__entities)

    def get_launch_arguments(
        self, conditional_inclusion: bool = False
    ) -> list[DeclareLaunchArgument]:
        """Return the launch arguments declared in this description, first declaration winning.

        Nested entities count (groups, handlers); an argument that sits under a condition is
        marked `conditionally_included`. Included files are not opened: their arguments are
        given by the include.
        """
        from ar4sim.launch.actions.declare_launch_argument import DeclareLaunchArgument
        from ar4sim.launch.actions.include_launch_description import IncludeLaunchDescription

        found: list[DeclareLaunchArgument] = []

        def walk(entities: Iterable[LaunchDescriptionEntity], conditional: bool) -> None:
            for entity in entities:
                if isinstance(entity, DeclareLaunchArgument):
                    if all(entity.name != other.name for other in found):
                        entity.conditionally_included = conditional or entity.condition is not None
                        found.append(entity)
                    continue
                if isinstance(entity, IncludeLaunchDescription):
                    continue
                walk(entity.describe_sub_entities(), conditional)
                for _reason, sub in entity.describe_conditional_sub_entities():
                    walk(sub, True)

        walk(self.__entities, conditional_inclusion)
        return found


def _check_entity(entity: object) -> None:
    if not isinstance(entity, LaunchDescriptionEntity):
        raise TypeError(
            f"a LaunchDescription holds actions and descriptions, got {type(entity).__name__}: "
            f"{entity!r}"
        )
