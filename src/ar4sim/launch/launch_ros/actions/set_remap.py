"""`<set_remap from= to=>`: every node visited later in this scope gets this remapping."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.launch.assignment_action import AssignmentAction
from ar4sim.launch.frontend.expose import expose_action
from ar4sim.launch.launch_ros.scoped_list import append_scoped

if TYPE_CHECKING:
    from ar4sim.launch.frontend.entity import Entity
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType

ROS_REMAPS = "ros_remaps"
"""The launch configuration that holds the scoped (from, to) remappings."""


@expose_action("set_remap")
class SetRemap(AssignmentAction):
    """Add the remapping `src` → `dst` for the nodes that follow in this scope."""

    def __init__(
        self, src: SomeSubstitutionsType, dst: SomeSubstitutionsType, **kwargs: Any
    ) -> None:
        super().__init__(src, dst, **kwargs)

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> SetRemap:
        """Build from `<set_remap from= to=>`."""
        return cls(
            parser.required_text(entity, "from"),
            parser.required_text(entity, "to"),
            condition=parser.parse_condition(entity),
        )

    def assign(self, context: LaunchContext, name: str, value: str) -> None:
        """Append the remapping `name` → `value` (to a new list: an outer scope keeps its own)."""
        append_scoped(context, ROS_REMAPS, (name, value))
