"""`<let name= value=>`: set a launch configuration in the current scope."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.assignment_action import AssignmentAction
from ar4sim.launch.frontend.expose import expose_action

if TYPE_CHECKING:
    from ar4sim.launch.frontend.entity import Entity
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_context import LaunchContext


@expose_action("let")
class SetLaunchConfiguration(AssignmentAction):
    """Set configuration `name` to the evaluated `value`."""

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> SetLaunchConfiguration:
        """Build from `<let name= value=>`."""
        return cls.parse_name_value(entity, parser)

    def assign(self, context: LaunchContext, name: str, value: str) -> None:
        """Set the configuration."""
        context.launch_configurations[name] = value
