"""Open a frame of context locals (the current launch file's path)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.action import Action

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity


class PushLocals(Action):
    """Open a frame of context locals (the current launch file's path)."""

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Act on the context's stack."""
        context._push_locals()
        return None
