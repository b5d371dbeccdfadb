"""Restore the launch environment saved by the matching push."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.action import Action

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity


class PopEnvironment(Action):
    """Restore the launch environment saved by the matching push."""

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Act on the context's stack."""
        context._pop_environment()
        return None
