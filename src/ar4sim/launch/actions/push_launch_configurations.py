"""Save the launch configurations, so that a later pop restores them."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.action import Action

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity


class PushLaunchConfigurations(Action):
    """Save the launch configurations, so that a later pop restores them."""

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Act on the context's stack."""
        context._push_launch_configurations()
        return None
