"""`<set_env name= value=>`: set an environment variable for the processes started later."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.assignment_action import AssignmentAction
from ar4sim.launch.frontend.expose import expose_action

if TYPE_CHECKING:
    from ar4sim.launch.frontend.entity import Entity
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_context import LaunchContext


@expose_action("set_env")
class SetEnvironmentVariable(AssignmentAction):
    """Set `name` to `value` in the launch environment (not in this process's os.environ)."""

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> SetEnvironmentVariable:
        """Build from `<set_env name= value=>`."""
        return cls.parse_name_value(entity, parser)

    def assign(self, context: LaunchContext, name: str, value: str) -> None:
        """Set the variable in `context.environment`."""
        context.environment[name] = value
