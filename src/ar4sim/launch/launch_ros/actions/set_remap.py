"""`<set_remap from= to=>`: every node visited later in this scope gets this remapping."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.launch.action import Action
from ar4sim.launch.frontend.expose import expose_action
from ar4sim.launch.launch_ros.scoped_list import append_scoped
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

ROS_REMAPS = "ros_remaps"
"""The launch configuration that holds the scoped (from, to) remappings."""


@expose_action("set_remap")
class SetRemap(Action):
    """Add the remapping `src` → `dst` for the nodes that follow in this scope."""

    def __init__(
        self, src: SomeSubstitutionsType, dst: SomeSubstitutionsType, **kwargs: Any
    ) -> None:
        super().__init__(**kwargs)
        self.__src = normalize_to_list_of_substitutions(src)
        self.__dst = normalize_to_list_of_substitutions(dst)

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> SetRemap:
        """Build from `<set_remap from= to=>`."""
        return cls(
            parser.required_text(entity, "from"),
            parser.required_text(entity, "to"),
            condition=parser.parse_condition(entity),
        )

    def describe(self) -> str:
        """Return `SetRemap(from, to)`."""
        return (
            f"SetRemap({describe_substitutions(self.__src)}, {describe_substitutions(self.__dst)})"
        )

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Append the remapping (to a new list, so an outer scope keeps its own)."""
        pair = (
            perform_substitutions(context, self.__src),
            perform_substitutions(context, self.__dst),
        )
        append_scoped(context, ROS_REMAPS, pair)
        return None
