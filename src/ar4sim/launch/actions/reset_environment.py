"""`<reset_env/>`: undo every change earlier actions made to the launch environment."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.action import Action
from ar4sim.launch.frontend.expose import expose_action

if TYPE_CHECKING:
    from ar4sim.launch.frontend.entity import Entity
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity


@expose_action("reset_env")
class ResetEnvironment(Action):
    """Set the launch environment back to what it was when the context was made.

    That is the environment ar4sim was started with: processes started later see none of the
    variables set, unset or appended before this action.
    """

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> ResetEnvironment:
        """Build from `<reset_env/>`."""
        return cls(condition=parser.parse_condition(entity))

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Reset the environment."""
        context._reset_environment()
        return None
